// Paper 002 on the wire (issue 14, items 6 and 7): the table view of a snapshot of the Doro
// scene (rows, blocking objects, the overlay and the label image the page hit-tests), voice
// selection from espeak-ng audio posted as the page posts it, every bad request a 4xx naming
// the field, and the fetch as a robot job with its stages, stopped by the e-stop.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../test_utilities/espeak.h"
#include "../test_utilities/served_workstation.h"
#include "common/image_io.h"
#include "voice/audio.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

WorkstationParams DoroRows() {
  WorkstationParams p;
  p.scene_path = fs::path(TANDEM_SOURCE_DIR) / "scenes/doro_rows.json";
  return p;
}

ServedOptions DoroWithRobot() {
  ServedOptions o = WithRobot();
  o.workstation = DoroRows();
  return o;
}

using tandem::testing::Speak;

std::string Snapshot(httplib::Client& c) {
  const auto r = c.Post("/api/v1/snapshots", "{}", "application/json");
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no answer");
  return r ? json::parse(r->body)["id"].get<std::string>() : "";
}

json Voice(httplib::Client& c, const std::string& snapshot, const std::string& text) {
  const std::string wav = Speak(text);
  EXPECT_FALSE(wav.empty()) << "espeak-ng is not installed (./tandem.sh install)";
  const auto r = c.Post("/api/v1/voice?snapshot=" + snapshot, wav, "audio/wav");
  EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
  return r ? json::parse(r->body) : json();
}

void ExpectError(const httplib::Result& r, int status, const std::string& field) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  const json e = json::parse(r->body);
  ASSERT_TRUE(e.contains("error")) << r->body;
  EXPECT_EQ(e["error"]["field"], field) << r->body;
}

TEST(FetchApi, TheTableViewShowsRowsBlockersAndLabels) {
  ServedWorkstation srv("fetch_table", WithWorkstation(DoroRows()));
  auto c = srv.Client();
  const std::string id = Snapshot(c);
  const auto r = c.Get("/api/v1/snapshots/" + id + "/table");
  ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
  const json t = json::parse(r->body);
  ASSERT_TRUE(t["table_found"]) << t["reason"];
  EXPECT_NEAR(t["table_height_m"].get<double>(), 0.80, 0.01);
  EXPECT_EQ(t["strategy"], 2);
  ASSERT_EQ(t["objects"].size(), 6U);
  int back = 0;
  for (const json& o : t["objects"]) back += o["row"] == "back" ? 1 : 0;
  EXPECT_EQ(back, 3);
  // Every back-row object has the front one in its column in its way.
  for (const json& o : t["objects"]) {
    if (o["row"] != "back") continue;
    ASSERT_TRUE(t["blocking"].contains(std::to_string(o["id"].get<int>()))) << o.dump();
  }
  for (const char* w : {"front", "back", "yellow", "bottle", "box", "pick", "cancel"}) {
    EXPECT_NE(std::find(t["grammar_words"].begin(), t["grammar_words"].end(), w),
              t["grammar_words"].end())
        << w;
  }
  // The label image: the frame's size, each object's id where its pixels are.
  const auto labels = c.Get(t["urls"]["labels"].get<std::string>());
  ASSERT_TRUE(labels && labels->status == 200);
  const auto png = DecodePng(std::vector<uint8_t>(labels->body.begin(), labels->body.end()));
  ASSERT_EQ(png.width(), t["width"].get<int>());
  ASSERT_EQ(png.height(), t["height"].get<int>());
  ASSERT_EQ(png.channels(), 1);
  for (const json& o : t["objects"]) {
    const int oid = o["id"];
    int pixels = 0;
    for (size_t i = 0; i < png.size(); ++i) pixels += png.data()[i] == oid ? 1 : 0;
    EXPECT_GT(pixels, 200) << "object " << oid;
  }
  const auto overlay = c.Get(t["urls"]["overlay"].get<std::string>());
  ASSERT_TRUE(overlay && overlay->status == 200);
  EXPECT_EQ(overlay->get_header_value("Content-Type"), "image/png");
  ExpectError(c.Get("/api/v1/snapshots/nope/table"), 404, "id");
}

TEST(FetchApi, VoiceSelectsTheObjectItNamesAndRefusesWhatItCannot) {
  ServedWorkstation srv("fetch_voice", WithWorkstation(DoroRows()));
  auto c = srv.Client();
  const std::string id = Snapshot(c);

  json v = Voice(c, id, "pick the back row yellow bottle");
  ASSERT_TRUE(v["accepted"]) << v.dump();
  EXPECT_EQ(v["phrase"], "pick the back row yellow bottle");
  EXPECT_EQ(v["command"]["kind"], "pick");
  EXPECT_EQ(v["selection"]["query"], "back yellow bottle");
  ASSERT_EQ(v["selection"]["object_ids"].size(), 1U);
  const auto t = json::parse(c.Get("/api/v1/snapshots/" + id + "/table")->body);
  for (const json& o : t["objects"]) {
    if (o["id"] == v["selection"]["object_ids"][0]) {
      EXPECT_EQ(o["row"], "back");
      EXPECT_EQ(o["color"], "yellow");
      EXPECT_EQ(o["kind"], "bottle");
    }
  }

  v = Voice(c, id, "front row");
  ASSERT_TRUE(v["accepted"]) << v.dump();
  EXPECT_EQ(v["command"]["kind"], "select");
  EXPECT_EQ(v["selection"]["row"], "front");
  EXPECT_EQ(v["selection"]["object_ids"].size(), 3U);

  v = Voice(c, id, "cancel");
  ASSERT_TRUE(v["accepted"]) << v.dump();
  EXPECT_EQ(v["command"]["kind"], "cancel");
  EXPECT_TRUE(v["selection"].is_null());

  v = Voice(c, id, "switch off the television");
  EXPECT_FALSE(v["accepted"]) << v.dump();
  EXPECT_FALSE(v["reason"].get<std::string>().empty());
  EXPECT_TRUE(v["command"].is_null());
}

TEST(FetchApi, BadVoiceRequestsNameTheField) {
  ServedWorkstation srv("fetch_voice_bad", WithWorkstation(DoroRows()));
  auto c = srv.Client();
  const std::string id = Snapshot(c);
  const std::string wav = Speak("cancel");
  ExpectError(c.Post("/api/v1/voice", wav, "audio/wav"), 400, "snapshot");
  ExpectError(c.Post("/api/v1/voice?snapshot=nope", wav, "audio/wav"), 404, "snapshot");
  ExpectError(c.Post("/api/v1/voice?snapshot=" + id, "not audio", "audio/wav"), 400, "audio");
  voice::Audio long_phrase;
  long_phrase.sample_rate = 16000;
  long_phrase.samples.assign(16000 * 20, 0);
  ExpectError(c.Post("/api/v1/voice?snapshot=" + id, voice::EncodeWav(long_phrase), "audio/wav"),
              400, "duration");
  voice::Audio huge;
  huge.sample_rate = 48000;
  huge.samples.assign(48000 * 12, 0);  // 1.1 MB: over the server's body limit
  const auto r = c.Post("/api/v1/voice?snapshot=" + id, voice::EncodeWav(huge), "audio/wav");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
}

TEST(FetchApi, TheFetchJobRunsItsStagesAndStopsOnTheEStop) {
  ServedWorkstation srv("fetch_job", DoroWithRobot());
  auto c = srv.Client();
  // Bad bodies name the field.
  ExpectError(c.Post("/api/v1/jobs", json({{"fetch", {{"target", "back purple banana"}}}}).dump(),
                     "application/json"),
              400, "fetch.target");
  ExpectError(c.Post("/api/v1/jobs",
                     json({{"fetch", {{"target", "back yellow bottle"}, {"strategy", 4}}}}).dump(),
                     "application/json"),
              400, "fetch.strategy");
  const auto r =
      c.Post("/api/v1/jobs", json({{"fetch", {{"target", "back yellow bottle"}}}}).dump(),
             "application/json");
  ASSERT_TRUE(r && r->status == 201) << (r ? r->body : "no answer");
  const std::string job = json::parse(r->body)["id"];
  json j = WaitRunningAt(c, job, "remove");
  ASSERT_EQ(j["state"], "running") << j.dump();
  EXPECT_EQ(j["stages"], json({"search", "neck", "select", "remove", "pick"})) << j.dump();
  const auto stop = c.Post("/api/v1/estop", json({{"reason", "test"}}).dump(), "application/json");
  ASSERT_TRUE(stop && stop->status == 200);
  j = WaitRunningAt(c, job, "never");
  EXPECT_EQ(j["state"], "cancelled") << j.dump();
  EXPECT_EQ(j["stage"], "remove");
  ExpectFrozen(c, "after the e-stop during the removal");
}

}  // namespace
}  // namespace tandem::app

// The robot job routes (issue 4, items 6 and 7) over real HTTP against a simulated
// workstation whose world is the executor's physics: a selection's fit picked with a
// previewed plan (drawn in the 3D view), confirmed, run to done, the can where it was put in
// the next snapshot and in /api/v1/state, the job row in tandem.sqlite; every bad request a
// 4xx naming the field; the e-stop refusing jobs until released.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../test_utilities/served_workstation.h"
#include "app/api_routes.h"
#include "app/job_record.h"
#include "app/job_routes.h"
#include "app/live_camera_source.h"
#include "app/task_names.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "store/store.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr char kTarget[] = "soup_can";

using Served = ServedWorkstation;

// The operator, who sees where the object stands (the simulation's state), places its model
// in the world model by hand (POST /api/v1/world/objects); the id a job names.
int PlaceByHand(httplib::Client& c, const std::string& name) {
  const auto r = c.Get("/api/v1/state");
  EXPECT_TRUE(r && r->status == 200);
  if (!r) return -1;
  const json state = json::parse(r->body);
  for (const json& o : state["scene"]["objects"]) {
    if (o["name"] != name) continue;
    const auto p =
        c.Post("/api/v1/world/objects",
               json({{"model", name}, {"xyz_m", o["xyz_m"]}, {"yaw_rad", o["yaw_rad"]}}).dump(),
               "application/json");
    EXPECT_TRUE(p && p->status == 201) << (p ? p->body : "no answer");
    return p && p->status == 201 ? json::parse(p->body)["id"].get<int>() : -1;
  }
  ADD_FAILURE() << "no object " << name << " in the state";
  return -1;
}

json Post(httplib::Client& c, const std::string& path, const json& body, int want_status) {
  const auto r = c.Post(path, body.dump(), "application/json");
  EXPECT_TRUE(r) << path;
  if (!r) return json();
  EXPECT_EQ(r->status, want_status) << path << " " << r->body;
  return json::parse(r->body);
}

json Get(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path);
  EXPECT_TRUE(r && r->status == 200) << path;
  return r ? json::parse(r->body) : json();
}

void ExpectError(httplib::Client& c, const std::string& path, const json& body, int status,
                 const std::string& code, const std::string& field) {
  const auto r = c.Post(path, body.dump(), "application/json");
  ASSERT_TRUE(r) << path;
  EXPECT_EQ(r->status, status) << body.dump() << " -> " << r->body;
  const json e = json::parse(r->body);
  ASSERT_TRUE(e.contains("error")) << r->body;
  EXPECT_EQ(e["error"]["code"], code) << r->body;
  if (field.empty()) {
    EXPECT_TRUE(e["error"]["field"].is_null()) << r->body;
  } else {
    EXPECT_EQ(e["error"]["field"], field) << r->body;
  }
}

std::vector<uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

/** Polls GET /api/v1/jobs/{id} until its state is one of `states` (bounded, not timed). */
json WaitJob(httplib::Client& c, const std::string& id, const std::vector<std::string>& states) {
  const auto deadline = Clock::now() + std::chrono::seconds(300);
  json j;
  while (Clock::now() < deadline) {
    j = Get(c, "/api/v1/jobs/" + id);
    for (const auto& s : states) {
      if (j["state"] == s) return j;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ADD_FAILURE() << "job " << id << " stuck: " << j.dump();
  return j;
}

/** Label image of a new snapshot, and the target's label. */
std::pair<ImageU16, int> SnapshotLabels(httplib::Client& c, std::string* id = nullptr) {
  const std::string sid = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  if (id != nullptr) *id = sid;
  int label = 0;
  const json state = Get(c, "/api/v1/state");
  for (const json& o : state["scene"]["objects"]) {
    if (o["name"] == kTarget) label = o["label"];
  }
  const auto png = c.Get("/api/v1/snapshots/" + sid + "/labels16.png");
  EXPECT_TRUE(png && png->status == 200);
  return {DecodePng16(Bytes(png->body)), label};
}

/** Bounding box (x0, y0, x1, y1) and centroid of `label`'s pixels. */
struct Box {
  int x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1;
  double cu = 0, cv = 0;
  int64_t n = 0;
};
Box LabelBox(const ImageU16& labels, int label) {
  Box b;
  for (int v = 0; v < labels.height(); ++v) {
    for (int u = 0; u < labels.width(); ++u) {
      if (labels.at(u, v) != label) continue;
      b.x0 = std::min(b.x0, u), b.x1 = std::max(b.x1, u);
      b.y0 = std::min(b.y0, v), b.y1 = std::max(b.y1, v);
      b.cu += u, b.cv += v, ++b.n;
    }
  }
  if (b.n > 0) b.cu /= b.n, b.cv /= b.n;
  return b;
}

/** Mean absolute difference of two decoded JPEGs of the same size, 0..255. */
double MeanDiff(const ImageRgb8& a, const ImageRgb8& b) {
  EXPECT_EQ(a.width(), b.width());
  double sum = 0;
  for (int v = 0; v < a.height(); ++v) {
    for (int u = 0; u < a.width(); ++u) {
      for (int k = 0; k < 3; ++k) sum += std::abs(int(a.at(u, v, k)) - int(b.at(u, v, k)));
    }
  }
  return sum / (3.0 * a.width() * a.height());
}

ImageRgb8 View(httplib::Client& c) {
  const auto r = c.Get("/api/v1/view.jpg?width=320&height=240");
  EXPECT_TRUE(r && r->status == 200);
  return DecodeJpeg(Bytes(r->body));
}

TEST(JobApi, SelectionFitPickedWithPreviewConfirmedAndSeenMovedInTheNextSnapshot) {
  Served srv("job_pick", WithRobot());
  auto c = srv.Client();
  std::string sid;
  const auto [labels, label] = SnapshotLabels(c, &sid);
  const Box before = LabelBox(labels, label);
  ASSERT_GT(before.n, 200);
  const json rect = {{"x", before.x0 - 10},
                     {"y", before.y0 - 10},
                     {"width", before.x1 - before.x0 + 21},
                     {"height", before.y1 - before.y0 + 21}};
  const std::string sel =
      Post(c, "/api/v1/snapshots/" + sid + "/selections", {{"rect", rect}}, 201)["id"];
  // A job before the fit arrived is refused with the reason, or (fast fit) accepted later.
  json fit;
  const auto deadline = Clock::now() + std::chrono::seconds(240);
  while (Clock::now() < deadline) {
    fit = Get(c, "/api/v1/selections/" + sel)["fit"];
    if (fit.is_object() && fit["status"] != "pending") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_EQ(fit["status"], "ok") << fit.dump();
  ASSERT_EQ(fit["model"], kTarget);

  const ImageRgb8 view0 = View(c);
  const json place = {0.55, -0.20};
  json job = Post(c, "/api/v1/jobs", {{"selection_id", sel}, {"place_xy_m", place}}, 201);
  EXPECT_EQ(job["state"], "queued");
  EXPECT_EQ(job["object"], kTarget);
  EXPECT_TRUE(job["fitted"]);
  EXPECT_TRUE(job["confirm_first"]);
  const std::string id = job["id"];
  job = WaitJob(c, id, {"awaiting_confirmation", "failed"});
  ASSERT_EQ(job["state"], "awaiting_confirmation") << job.dump();
  ASSERT_TRUE(job["preview"].is_object());
  EXPECT_EQ(job["preview"]["status"], "planned");
  EXPECT_GE(job["preview"]["tool_path_m"].size(), 5u);
  // The 3D view draws the plan while it waits; the snapshot camera never does.
  const ImageRgb8 view1 = View(c);
  EXPECT_GT(MeanDiff(view0, view1), 0.5) << "the plan is not drawn in the 3D view";

  job = Post(c, "/api/v1/jobs/" + id + "/confirm", json::object(), 200);
  EXPECT_EQ(job["state"], "running");
  job = WaitJob(c, id, {"done", "failed", "cancelled"});
  ASSERT_EQ(job["state"], "done") << job.dump();
  EXPECT_DOUBLE_EQ(job["progress"].get<double>(), 1.0);
  EXPECT_TRUE(job["outcome"]["lifted"]);
  EXPECT_TRUE(job["outcome"]["placed"]) << job["outcome"].dump();
  EXPECT_EQ(job["outcome"]["grasp"]["index"], job["preview"]["grasp_index"]);
  // The world is physics': the state and the next snapshot show the can at the target.
  const json state = Get(c, "/api/v1/state");
  for (const json& o : state["scene"]["objects"]) {
    if (o["name"] != kTarget) continue;
    EXPECT_NEAR(o["xyz_m"][0].get<double>(), 0.55, 0.03) << o.dump();
    EXPECT_NEAR(o["xyz_m"][1].get<double>(), -0.20, 0.03) << o.dump();
  }
  const auto [labels2, label2] = SnapshotLabels(c);
  const Box after = LabelBox(labels2, label2);
  ASSERT_GT(after.n, 100);
  EXPECT_GT(std::hypot(after.cu - before.cu, after.cv - before.cv), 30.0)
      << "the can did not move in the image";
  EXPECT_EQ(Post(c, "/api/v1/jobs/" + id + "/confirm", json::object(), 409)["error"]["code"],
            "bad_state");
  // Recorded: the job's row in tandem.sqlite.
  const auto rows = srv.recorder().List();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].job_id, id);
  EXPECT_EQ(rows[0].state, "done");
  EXPECT_TRUE(rows[0].lifted);
  EXPECT_EQ(rows[0].origin, sel);
  EXPECT_EQ(json::parse(rows[0].job_json)["outcome"]["status"], "success");
}

TEST(JobApi, BadRequestsAre4xxNamingTheFieldAndTheEStopRefusesJobsUntilReleased) {
  Served srv("job_errors", WithRobot());
  auto c = srv.Client();
  ExpectError(c, "/api/v1/jobs", json::object(), 400, "invalid_field", "perceived_object");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", 4711}}, 404, "not_found",
              "perceived_object");
  ExpectError(c, "/api/v1/world/objects", {{"model", "teapot"}, {"xyz_m", {0.6, 0, 0.8}}}, 422,
              "unknown_model", "model");
  ExpectError(c, "/api/v1/world/objects", {{"model", kTarget}, {"xyz_m", {0.6, 0}}}, 400,
              "invalid_field", "xyz_m");
  const int can = PlaceByHand(c, kTarget);
  ASSERT_GE(can, 0);
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}, {"selection_id", "x"}}, 400,
              "invalid_field", "perceived_object");
  ExpectError(c, "/api/v1/jobs", {{"selection_id", "sel-none"}}, 404, "not_found", "selection_id");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}, {"place_xy_m", {5.0, 0.0}}}, 400,
              "invalid_field", "place_xy_m");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}, {"place_xy_m", "here"}}, 400,
              "invalid_field", "place_xy_m");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}, {"grasp", -1}}, 400, "out_of_range",
              "grasp");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}, {"grasp", 1.5}}, 400, "invalid_field",
              "grasp");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}, {"confirm_first", "yes"}}, 400,
              "invalid_field", "confirm_first");
  ExpectError(c, "/api/v1/jobs/job-9999/cancel", json::object(), 404, "not_found", "id");
  ExpectError(c, "/api/v1/jobs/job-9999/confirm", json::object(), 404, "not_found", "id");
  EXPECT_EQ(c.Get("/api/v1/jobs/job-9999")->status, 404);

  // A job waiting for confirmation is cancelled by the e-stop; jobs are refused until release.
  const json j = Post(c, "/api/v1/jobs", {{"perceived_object", can}}, 201);
  WaitJob(c, j["id"], {"awaiting_confirmation"});
  EXPECT_TRUE(Post(c, "/api/v1/estop", {{"reason", "operator test"}}, 200)["engaged"]);
  EXPECT_TRUE(Get(c, "/api/v1/state")["estop"]["engaged"]);
  const json cancelled = WaitJob(c, j["id"], {"cancelled"});
  EXPECT_EQ(cancelled["message"], "operator test");
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", can}}, 409, "estop_engaged", "");
  EXPECT_FALSE(Post(c, "/api/v1/estop/release", json::object(), 200)["engaged"]);
  const json again =
      Post(c, "/api/v1/jobs", {{"perceived_object", can}, {"confirm_first", false}}, 201);
  EXPECT_EQ(Post(c, "/api/v1/jobs/" + again["id"].get<std::string>() + "/cancel", json::object(),
                 200)["id"],
            again["id"]);
  WaitJob(c, again["id"], {"cancelled"});
  const json list = Get(c, "/api/v1/jobs");
  EXPECT_EQ(list["jobs"].size(), 2u);
  EXPECT_FALSE(list["estop"]["engaged"]);
}

// Issue 10, item 1: no body can refuse the e-stop. Each class of bad body engages it (200,
// engaged), a job waiting is cancelled, and the reason is kept only when it is a clean string.
TEST(JobApi, EveryPostToTheEStopEngagesItWhateverItsBody) {
  Served srv("estop_bodies", WithRobot());
  auto c = srv.Client();
  const int can = PlaceByHand(c, kTarget);
  ASSERT_GE(can, 0);
  struct Body {
    const char* what;
    std::string body, type;
  };
  const std::vector<Body> bodies = {
      {"empty", "", "application/json"},
      {"malformed JSON", "{\"reason\": ", "application/json"},
      {"text/plain", "stop!", "text/plain"},
      {"not UTF-8", std::string("{\"reason\": \"\xff\xfe\x80\"}"), "application/json"},
      {"not UTF-8 outside JSON", std::string("\xc3\x28\xa0\xa1"), "application/octet-stream"},
      {"an array", "[1, 2]", "application/json"},
      {"a number out of range", "{\"reason\": 1e309}", "application/json"},
      {"reason of the wrong type", "{\"reason\": {\"a\": 1}}", "application/json"},
      {"deep nesting", std::string(5000, '[') + std::string(5000, ']'), "application/json"},
      {"control characters", "{\"reason\": \"a\\u0000b\\nc\"}", "application/json"},
  };
  for (const Body& b : bodies) {
    const json j = Post(c, "/api/v1/jobs", {{"perceived_object", can}}, 201);
    WaitJob(c, j["id"], {"awaiting_confirmation"});
    const auto r = c.Post("/api/v1/estop", b.body, b.type);
    ASSERT_TRUE(r) << b.what;
    EXPECT_EQ(r->status, 200) << b.what << ": " << r->body;
    EXPECT_TRUE(Get(c, "/api/v1/estop")["engaged"]) << b.what;
    const json stopped = WaitJob(c, j["id"], {"cancelled"});
    const std::string reason = stopped["message"];
    for (const char ch : reason) {
      EXPECT_TRUE(ch >= 0x20 && ch <= 0x7e) << b.what << ": reason \"" << reason << "\"";
    }
    EXPECT_FALSE(Post(c, "/api/v1/estop/release", json::object(), 200)["engaged"]) << b.what;
  }
  // A clean reason is kept, at most 200 characters.
  const json j = Post(c, "/api/v1/jobs", {{"perceived_object", can}}, 201);
  WaitJob(c, j["id"], {"awaiting_confirmation"});
  EXPECT_TRUE(Post(c, "/api/v1/estop", {{"reason", std::string(300, 'x')}}, 200)["engaged"]);
  EXPECT_EQ(WaitJob(c, j["id"], {"cancelled"})["message"], std::string(200, 'x'));
}

// Issue 10, item 3: the e-stop during a running pick freezes the arm: /state's joints stay
// within 1 mrad over the next 30 control ticks (0.5 s), the job ends cancelled.
TEST(JobApi, TheEStopFreezesARunningPick) {
  ServedOptions o = WithRobot();
  o.sim_speed = 1.0;  // real time: the pick is still moving when the stop comes
  Served srv("estop_running_pick", o);
  auto c = srv.Client();
  const int can = PlaceByHand(c, kTarget);
  ASSERT_GE(can, 0);
  const json j =
      Post(c, "/api/v1/jobs", {{"perceived_object", can}, {"confirm_first", false}}, 201);
  json running = WaitJob(c, j["id"], {"running"});
  // Well into the motion: past the first stage.
  for (int i = 0; i < 400 && running["progress"].get<double>() < 0.15; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    running = Get(c, "/api/v1/jobs/" + j["id"].get<std::string>());
  }
  ASSERT_EQ(running["state"], "running") << running.dump();
  EXPECT_GT(JointMotion(c, 150), 1e-3) << "the arm was not moving: the freeze would prove nothing";
  EXPECT_TRUE(Post(c, "/api/v1/estop", json::object(), 200)["engaged"]);
  ExpectFrozen(c, "a running pick at " + running["stage"].get<std::string>());
  const json end = WaitJob(c, j["id"], {"cancelled"});
  EXPECT_NE(end["outcome"].is_null() ? "" : end["outcome"]["status"].get<std::string>(), "success");
  std::printf("stopped %s at %s (%.0f %%)\n", j["id"].get<std::string>().c_str(),
              running["stage"].get<std::string>().c_str(), 100 * running["progress"].get<double>());
}

/**
 * Runs a pick of `object` at real time until its job reports `stage`, engages the e-stop and
 * checks the freeze: the joints in /state within 1 mrad for 30 ticks and no command reaching
 * the simulated robot (issue 10, item 3).
 */
void EStopAt(const std::string& object, const std::string& stage) {
  ServedOptions o = WithRobot();
  o.sim_speed = 1.0;  // real time: each stage lasts long enough to be caught
  Served srv("estop_at_" + stage, o);
  auto c = srv.Client();
  const int perceived = PlaceByHand(c, object);
  ASSERT_GE(perceived, 0);
  const json j =
      Post(c, "/api/v1/jobs", {{"perceived_object", perceived}, {"confirm_first", false}}, 201);
  const std::string id = j["id"];
  const json now = WaitRunningAt(c, id, stage);
  ASSERT_EQ(now["state"], "running") << "the pick never reached " << stage << ": " << now.dump();
  ASSERT_EQ(now["stage"], stage) << now.dump();
  // Something moves at this stage (the arm, the fingers or the base), or the freeze would
  // prove nothing.
  const double moved = JointMotion(c, 120);
  std::printf("%s: joints moved %.2e rad in 120 ms before the stop\n", stage.c_str(), moved);
  EXPECT_GT(moved, 1e-4) << "nothing moved during " << stage;
  EXPECT_TRUE(Post(c, "/api/v1/estop", json::object(), 200)["engaged"]);
  ExpectFrozen(c, object + " stopped at " + stage, &srv.executor());
  const json end = WaitJob(c, id, {"cancelled", "failed", "done"});
  EXPECT_EQ(end["state"], "cancelled") << end.dump();
  // A new job is refused while the e-stop is engaged, and nothing moves.
  ExpectError(c, "/api/v1/jobs", {{"perceived_object", perceived}}, 409, "estop_engaged", "");
  ExpectFrozen(c, object + " after the refused job", &srv.executor());
}

class EStopAtStage : public ::testing::TestWithParam<const char*> {};

// Every stage of a front-row pick (the gripper stages too), and the drive of a back-row one.
TEST_P(EStopAtStage, FreezesTheRobot) { EStopAt(kTarget, GetParam()); }

INSTANTIATE_TEST_SUITE_P(PickStages, EStopAtStage,
                         ::testing::Values("pregrasp", "approach", "close", "lift", "carry",
                                           "lower", "release", "retreat", "home"),
                         [](const auto& info) { return std::string(info.param); });

TEST(JobApi, TheEStopFreezesTheDriveBeforeABackRowPick) { EStopAt("saucer", "drive"); }

}  // namespace
}  // namespace tandem::app

// The /api/v1 routes over real HTTP on 127.0.0.1: a simulated and a replayed workstation.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../test_utilities/served_workstation.h"
#include "app/api_routes.h"
#include "app/live_camera_source.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "store/store.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Served = ServedWorkstation;

void ExpectJsonError(const httplib::Result& r, int status, const std::string& field) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  const json body = json::parse(r->body);
  ASSERT_TRUE(body.contains("error")) << r->body;
  EXPECT_TRUE(body["error"].contains("code"));
  EXPECT_TRUE(body["error"].contains("message"));
  if (!field.empty()) {
    EXPECT_EQ(body["error"]["field"], field) << r->body;
  }
}

TEST(Api, SimulatedSnapshotAndItsImages) {
  Served s("api_sim");
  auto c = s.Client();
  const auto state = c.Get("/api/v1/state");
  ASSERT_TRUE(state);
  ASSERT_EQ(state->status, 200);
  EXPECT_EQ(json::parse(state->body)["source"], "sim");

  const auto r = c.Post("/api/v1/snapshots", "{}", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json snap = json::parse(r->body);
  const auto color = c.Get(snap["urls"]["color"].get<std::string>());
  ASSERT_TRUE(color);
  EXPECT_EQ(color->get_header_value("Content-Type"), "image/jpeg");
  const ImageRgb8 img = DecodeJpeg(std::vector<uint8_t>(color->body.begin(), color->body.end()));
  EXPECT_EQ(img.width(), 640);
  const auto depth16 = c.Get(snap["urls"]["depth16"].get<std::string>());
  ASSERT_TRUE(depth16);
  const ImageU16 mm = DecodePng16(std::vector<uint8_t>(depth16->body.begin(), depth16->body.end()));
  EXPECT_EQ(mm.height(), 480);
  const auto pcd = c.Get(snap["urls"]["cloud"].get<std::string>());
  ASSERT_TRUE(pcd);
  EXPECT_EQ(pcd->body.rfind("# .PCD", 0), 0u);
  const auto view = c.Get("/api/v1/view.jpg?azimuth_deg=30&elevation_deg=20&distance_m=3");
  ASSERT_TRUE(view);
  EXPECT_EQ(view->status, 200);
  // The snapshot is recorded with its files.
  const auto rec = s.db().GetSnapshot(snap["id"].get<std::string>());
  ASSERT_TRUE(rec.has_value());
}

TEST(Api, TheWorldModelListsWhatTheRobotPerceived) {
  Served s("api_world");
  auto c = s.Client();
  auto world = c.Get("/api/v1/world");
  ASSERT_TRUE(world);
  ASSERT_EQ(world->status, 200);
  json w = json::parse(world->body);
  EXPECT_EQ(w["snapshots"], 0);
  EXPECT_TRUE(w["supports"].empty());
  EXPECT_TRUE(w["last_update"].is_null());
  for (int i = 0; i < 2; ++i) {
    const auto r = c.Post("/api/v1/snapshots", "{}", "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
  }
  world = c.Get("/api/v1/world");
  ASSERT_TRUE(world);
  ASSERT_EQ(world->status, 200);
  w = json::parse(world->body);
  EXPECT_EQ(w["snapshots"], 2);
  ASSERT_EQ(w["supports"].size(), 1u) << w.dump(1);
  const json& table = w["supports"][0];
  EXPECT_EQ(table["source"], "ransac");
  // The default scene's table top is 0.75 m high (the scene file; judged here, not used).
  EXPECT_NEAR(table["height_m"].get<double>(), 0.75, 0.015);
  EXPECT_GE(table["hull_m"].size(), 3u);
  EXPECT_GT(w["occupancy"]["occupied_voxels"].get<int>(), 100) << "the objects on the table";
  EXPECT_TRUE(w["last_update"]["support_found"].get<bool>());
  EXPECT_TRUE(w["objects"].empty()) << "no fit was added";
}

TEST(Api, RecordedPcdReplaysAndItsColorIsServed) {
  WorkstationParams p;
  p.replay_path =
      fs::path(TANDEM_SHARED_DATA_DIR) / "pcl-organized-rgbd/milk_cartoon_all_small_clorox.pcd";
  Served s("api_replay", WithWorkstation(p));
  auto c = s.Client();
  const auto r = c.Post("/api/v1/snapshots", "", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const json snap = json::parse(r->body);
  EXPECT_EQ(snap["source"].get<std::string>().rfind("recorded", 0), 0u) << snap.dump();
  EXPECT_FALSE(snap["urls"].contains("labels"));
  const auto color = c.Get(snap["urls"]["color"].get<std::string>());
  ASSERT_TRUE(color);
  ASSERT_EQ(color->status, 200);
  const ImageRgb8 img = DecodeJpeg(std::vector<uint8_t>(color->body.begin(), color->body.end()));
  ASSERT_EQ(img.width(), 640);
  ASSERT_EQ(img.height(), 480);
  // A real photo: many distinct colors, not a blank frame.
  std::set<int> colors;
  for (size_t i = 0; i + 2 < img.size(); i += 3 * 97) {
    colors.insert(img.vector()[i] << 16 | img.vector()[i + 1] << 8 | img.vector()[i + 2]);
  }
  EXPECT_GT(colors.size(), 200u);
}

TEST(Api, AuthAndBadRequestsGiveJsonErrors) {
  Served s("api_errors");
  auto anon = s.Client(false);
  ExpectJsonError(anon.Get("/api/v1/state"), 401, "");
  auto c = s.Client();
  ExpectJsonError(c.Post("/api/v1/head", "{not json", "application/json"), 400, "");
  ExpectJsonError(c.Post("/api/v1/head", R"({"pan_rad": 99})", "application/json"), 400, "pan_rad");
  ExpectJsonError(c.Post("/api/v1/head", R"({"tilt_rad": "down"})", "application/json"), 400,
                  "tilt_rad");
  ExpectJsonError(c.Get("/api/v1/snapshots/nope/color.jpg"), 404, "id");
  ExpectJsonError(c.Get("/api/v1/view.jpg?elevation_deg=120"), 400, "elevation_deg");
  ExpectJsonError(c.Get("/api/v1/view.jpg?target=1,2"), 400, "target");
  ExpectJsonError(c.Post("/api/v1/snapshots", R"({"noise": 3})", "application/json"), 400, "noise");
  const std::string huge(3 << 20, 'x');
  const auto big = c.Post("/api/v1/snapshots", huge, "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  // A good head move is answered with the new head state.
  const auto ok = c.Post("/api/v1/head", R"({"pan_rad": 0.2})", "application/json");
  ASSERT_TRUE(ok);
  ASSERT_EQ(ok->status, 200) << ok->body;
  EXPECT_NEAR(json::parse(ok->body)["pan_rad"].get<double>(), 0.2, 1e-12);
}

// Pointing the head at an object puts it at the image center of the next snapshot.
TEST(Api, HeadLooksAtAWorldPoint) {
  Served s("api_look_at");
  auto c = s.Client();
  const json state = json::parse(c.Get("/api/v1/state")->body);
  json target;
  for (const json& o : state["scene"]["objects"]) {
    if (o["name"] == "white_bowl") target = o;  // back row, left of the view's center
  }
  ASSERT_TRUE(target.is_object());
  const json xyz = target["xyz_m"];
  const json aim = {xyz[0], xyz[1], xyz[2].get<double>() + 0.03};
  const auto r = c.Post("/api/v1/head", json({{"look_at_m", aim}}).dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json head = json::parse(r->body);
  EXPECT_EQ(head["aim"]["status"], "aimed") << r->body;
  EXPECT_LT(head["aim"]["error_rad"].get<double>(), 1e-3);
  const json snap = json::parse(c.Post("/api/v1/snapshots", "{}", "application/json")->body);
  const auto png = c.Get("/api/v1/snapshots/" + snap["id"].get<std::string>() + "/labels16.png");
  ASSERT_TRUE(png && png->status == 200);
  const ImageU16 labels = DecodePng16(std::vector<uint8_t>(png->body.begin(), png->body.end()));
  double cu = 0, cv = 0;
  int64_t n = 0;
  for (int v = 0; v < labels.height(); ++v) {
    for (int u = 0; u < labels.width(); ++u) {
      if (labels.at(u, v) != target["label"].get<int>()) continue;
      cu += u, cv += v, ++n;
    }
  }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(cu / n, labels.width() / 2.0, 25.0);
  EXPECT_NEAR(cv / n, labels.height() / 2.0, 25.0);
  // Bad points are 4xx naming the field.
  ExpectJsonError(c.Post("/api/v1/head", R"({"look_at_m": [1, 2]})", "application/json"), 400,
                  "look_at_m");
}

// Issue 11: the snapshot list reads one page from the store; `before` pages back.
TEST(Api, SnapshotListPagesBackWithBefore) {
  Served s("api_snapshot_pages");
  auto c = s.Client();
  std::vector<std::string> taken;
  for (int i = 0; i < 3; ++i) {
    const auto r = c.Post("/api/v1/snapshots", "{}", "application/json");
    ASSERT_TRUE(r && r->status == 201);
    taken.push_back(json::parse(r->body)["id"].get<std::string>());
  }
  auto ids = [&](const std::string& query) {
    const auto r = c.Get("/api/v1/snapshots" + query);
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
    std::vector<std::string> out;
    if (!r) return out;
    const json body = json::parse(r->body);
    for (const json& snap : body["snapshots"]) {
      out.push_back(snap["id"].get<std::string>());
    }
    return out;
  };
  EXPECT_EQ(ids(""), taken);  // oldest first, as before
  EXPECT_EQ(ids("?limit=2"), (std::vector<std::string>{taken[1], taken[2]}));
  EXPECT_EQ(ids("?limit=2&before=" + taken[1]), (std::vector<std::string>{taken[0]}));
  EXPECT_TRUE(ids("?before=" + taken[0]).empty());
  ExpectJsonError(c.Get("/api/v1/snapshots?before=snap-nope"), 400, "before");
  ExpectJsonError(c.Get("/api/v1/snapshots?limit=0"), 400, "limit");
}

}  // namespace
}  // namespace tandem::app

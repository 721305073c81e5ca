// The /api/v1 routes over real HTTP on 127.0.0.1: a simulated and a replayed workstation.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/api_routes.h"
#include "app/live_camera_source.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "store/store.h"

// After the Eigen users: glibc's <resolv.h>, which httplib.h pulls in, defines `_res`.
#include <httplib.h>

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A workstation served on an ephemeral port, with a store in a fresh folder.
class Served {
 public:
  explicit Served(WorkstationParams p, const std::string& name) {
    dir_ = fs::temp_directory_path() / ("tandem_api_" + name);
    fs::remove_all(dir_);
    db_ = store::Store::Open(dir_);
    p.store = db_.get();
    ws_ = std::make_unique<Workstation>(p);
    server::ServerParams sp;
    sp.token = "test-token";
    http_ = std::make_unique<server::HttpServer>(sp);
    live_ = std::make_unique<LiveCameraSource>(*ws_, 20.0);
    RegisterApiRoutes(*http_, *ws_, events_, *live_);
    port_ = http_->Start();
  }
  ~Served() {
    events_.CloseAll();
    http_->Stop();
  }
  httplib::Client Client(bool with_token = true) const {
    httplib::Client c("127.0.0.1", port_);
    if (with_token) c.set_default_headers({{"Authorization", "Bearer test-token"}});
    c.set_read_timeout(30, 0);
    return c;
  }
  store::Store& db() { return *db_; }

 private:
  fs::path dir_;
  std::unique_ptr<store::Store> db_;
  std::unique_ptr<Workstation> ws_;
  server::EventHub events_;
  std::unique_ptr<LiveCameraSource> live_;
  std::unique_ptr<server::HttpServer> http_;
  int port_ = 0;
};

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
  Served s(WorkstationParams{}, "sim");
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

TEST(Api, RecordedPcdReplaysAndItsColorIsServed) {
  WorkstationParams p;
  p.replay_path =
      fs::path(TANDEM_SHARED_DATA_DIR) / "pcl-organized-rgbd/milk_cartoon_all_small_clorox.pcd";
  Served s(p, "replay");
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
  Served s(WorkstationParams{}, "errors");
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

}  // namespace
}  // namespace tandem::app

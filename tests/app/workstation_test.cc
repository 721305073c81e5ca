// Integration tests of the workstation: real scene files, real EGL rendering, the sensor
// model, and the `tandem` CLI on them.
#include "app/workstation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../test_utilities/temp_dir.h"
#include "app/live_camera_source.h"
#include "common/image_io.h"
#include "perception/simulated_operator.h"
#include "scene/object_generator.h"
#include "sensor/depth_model.h"
#include "sensor/snapshot_io.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

// URDF roll-pitch-yaw of a rotation: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d Rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(-std::clamp(R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

// Camera pose of the default robot, from a workstation on the default scene.
Eigen::Isometry3d DefaultCameraPose() {
  WorkstationParams p;
  p.scene_path = fs::path(TANDEM_SOURCE_DIR) / "scenes/default.json";
  return Workstation(p).CameraPose();
}

// A scene with the default robot and one cereal box whose bottom face (the plane z_O = 0)
// faces the head camera, square to its optical axis at depth `distance_m`.
fs::path WriteBoxScene(const fs::path& dir, double distance_m) {
  const Eigen::Isometry3d X_WC = DefaultCameraPose();
  const Eigen::Isometry3d X_WO = X_WC * Eigen::Translation3d(0, 0, distance_m);
  const Eigen::Vector3d rpy = Rpy(X_WO.linear()) * 180 / M_PI;
  const Eigen::Vector3d p = X_WO.translation();
  const std::string src = TANDEM_SOURCE_DIR;
  std::ofstream(dir / "box.json")
      << R"({"name": "box", "table": {"size_m": [0.6, 0.6], "height_m": 0.4, "pose": {"xy": [3.5, 3.5]}},
    "objects": [{"name": "box", "mesh": "builtin:cereal_box", "material": "opaque",
                 "pose": {"xyz": [)"
      << p.x() << "," << p.y() << "," << p.z() << R"(], "rpy_deg": [)" << rpy.x() << "," << rpy.y()
      << "," << rpy.z() << R"(]}}],
    "robot": {"urdf": ")"
      << src << R"(/robots/tandem_mm/urdf/tandem_mm.urdf", "package_paths": [")" << src
      << R"(/robots"],
              "joints": {"head_tilt_joint": 0.78, "shoulder_pan_joint": -1.5, "shoulder_lift_joint": 1.1,
                         "elbow_flex_joint": -2.0, "wrist_flex_joint": -1.0}}})";
  return dir / "box.json";
}

TEST(Workstation, NoiseFreeBoxDepthWithin2mm) {
  const fs::path dir = tandem::testing::UniqueTempDir("ws_box");
  for (const double d : {0.8, 1.5}) {
    WorkstationParams p;
    p.scene_path = WriteBoxScene(dir, d);
    Workstation ws(p);
    const auto snap = ws.TakeSnapshot(/*noise=*/false, std::nullopt);
    const auto& k = snap->intrinsics;
    // The face covers the image center; check a 21x21 window around it.
    int checked = 0;
    for (int v = int(k.cy_px) - 10; v <= int(k.cy_px) + 10; ++v) {
      for (int u = int(k.cx_px) - 10; u <= int(k.cx_px) + 10; ++u) {
        ASSERT_EQ(snap->labels->at(u, v), 1) << "pixel " << u << "," << v << " at d=" << d;
        EXPECT_NEAR(snap->depth_m.at(u, v), d, 0.002) << "pixel " << u << "," << v;
        const auto& pt = snap->cloud_C.at(u, v);
        EXPECT_NEAR(pt.z, d, 0.002);
        ++checked;
      }
    }
    EXPECT_EQ(checked, 441);
  }
}

TEST(Workstation, NoisyDepthErrorsMatchTheSensorModel) {
  const fs::path dir = tandem::testing::UniqueTempDir("ws_noise");
  const double d = 1.5;
  WorkstationParams p;
  p.scene_path = WriteBoxScene(dir, d);
  Workstation ws(p);
  const auto clean = ws.TakeSnapshot(false, std::nullopt);
  const auto noisy = ws.TakeSnapshot(true, std::nullopt);
  // Errors over the face's interior (edges have dropouts by design).
  double sum = 0, sum2 = 0;
  int n = 0, missing = 0;
  const auto& k = clean->intrinsics;
  auto interior = [&](int u, int v) {  // 5x5 on the face: away from its edge dropouts
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        if (!clean->labels->Contains(u + du, v + dv) || clean->labels->at(u + du, v + dv) != 1)
          return false;
      }
    }
    return true;
  };
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      if (!interior(u, v)) continue;
      const float z = noisy->depth_m.at(u, v);
      if (z == 0) {
        ++missing;
        continue;
      }
      const double e = z - clean->depth_m.at(u, v);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  sensor::DepthNoiseParams model = ws.camera().noise;
  model.image_focal_px = k.fx_px;
  const double expected = sensor::DepthErrorModel(model, d).total_sigma_m;
  EXPECT_NEAR(sd, expected, 0.15 * expected) << "measured sd " << sd << " model " << expected;
  EXPECT_LT(std::abs(mean), 0.2 * expected);
  EXPECT_LT(missing, n / 50);  // only speckle dropouts inside a flat face
}

// The live stream takes at most max_busy_fraction of a core: after a frame that took t, the
// next one starts no sooner than t * (1 / fraction - 1) later (here 3 t), whatever max_fps.
TEST(LiveCamera, PacesFramesToItsShareOfACore) {
  WorkstationParams p;
  Workstation ws(p);
  LiveCameraSource live(ws, {.max_fps = 1000.0, .max_busy_fraction = 0.25});
  using Clock = std::chrono::steady_clock;
  std::string jpeg;
  int64_t seq = -1;
  auto t0 = Clock::now();
  ASSERT_TRUE(live.NextJpeg(jpeg, seq, std::chrono::milliseconds(60000)));
  const auto first = Clock::now() - t0;  // the render alone (nothing to wait for)
  EXPECT_EQ(jpeg.substr(0, 2), "\xff\xd8");
  t0 = Clock::now();
  ASSERT_TRUE(live.NextJpeg(jpeg, seq, std::chrono::milliseconds(60000)));
  const auto second = Clock::now() - t0;  // 3 renders' wait, then a render
  EXPECT_GE(second, 3 * first) << "first " << first.count() << " ns, second " << second.count();
  EXPECT_EQ(seq, 1);
  // A caller that cannot wait that long gets no frame instead of one out of pace.
  EXPECT_FALSE(live.NextJpeg(jpeg, seq, std::chrono::milliseconds(0)));

  EXPECT_THROW(LiveCameraSource(ws, {.max_busy_fraction = 0.0}), std::invalid_argument);
  EXPECT_THROW(LiveCameraSource(ws, {.max_busy_fraction = 1.5}), std::invalid_argument);
  EXPECT_THROW(LiveCameraSource(ws, {.max_fps = 0.0}), std::invalid_argument);
}

TEST(Workstation, DefaultSceneSnapshotSeesEveryObject) {
  WorkstationParams p;
  Workstation ws(p);
  const auto snap = ws.TakeSnapshot(true, std::nullopt);
  ASSERT_TRUE(snap->labels.has_value());
  std::vector<int> pixels(snap->label_names.size(), 0);
  for (const uint16_t l : snap->labels->vector()) {
    if (l < pixels.size()) ++pixels[l];
  }
  for (const auto& obj : ws.scene().objects) {
    EXPECT_GT(pixels[obj.label], 200) << obj.name << " is not in view of the head camera";
  }
  // The wine glass is translucent: the sensor gives few points on it (paper 000, Fig. 4).
  int glass_pixels = 0, glass_points = 0;
  const auto glass = std::find_if(ws.scene().objects.begin(), ws.scene().objects.end(),
                                  [](const auto& o) { return o.name == "wine_glass"; });
  ASSERT_NE(glass, ws.scene().objects.end());
  for (size_t i = 0; i < snap->labels->size(); ++i) {
    if (snap->labels->vector()[i] != glass->label) continue;
    ++glass_pixels;
    glass_points += snap->depth_m.vector()[i] > 0 ? 1 : 0;
  }
  EXPECT_LT(glass_points, glass_pixels / 5);
}

TEST(Workstation, HeadLimitsAreEnforcedWithTheFieldName) {
  Workstation ws(WorkstationParams{});
  const HeadState h = ws.head();
  ASSERT_TRUE(h.available);
  const Eigen::Isometry3d before = ws.CameraPose();
  ws.SetHead(0.3, h.tilt_rad);
  EXPECT_FALSE(ws.CameraPose().isApprox(before));
  try {
    ws.SetHead(h.pan_upper_rad + 0.1, h.tilt_rad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pan_rad"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(ws.head().pan_rad, 0.3, 1e-12);  // a refused move changes nothing
}

TEST(Workstation, ViewRendersAJpeg) {
  Workstation ws(WorkstationParams{});
  FrameTiming t;
  const auto jpeg = ws.RenderViewJpeg({}, &t);
  ASSERT_GT(jpeg.size(), 1000u);
  EXPECT_EQ(jpeg[0], 0xFF);
  EXPECT_GT(t.render_ms, 0);
  OrbitViewRequest bad;
  bad.elevation_deg = 95;
  EXPECT_THROW(ws.RenderViewJpeg(bad), std::invalid_argument);
}

TEST(SnapshotCommand, WritesAllFilesAndFailsCleanlyOnBadInput) {
  const fs::path out = tandem::testing::UniqueTempDir("ws_cli");
  const std::string bin = TANDEM_BIN;
  const std::string cmd = bin + " snapshot --out " + (out / "snap").string() + " > " +
                          (out / "stdout.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* f : {"color.png", "depth.png", "depth_color.png", "labels.png", "labels16.png",
                        "cloud.pcd", "snapshot.json"}) {
    EXPECT_TRUE(fs::exists(out / "snap" / f)) << f;
  }
  const Snapshot back = sensor::ReadSnapshotFiles(out / "snap");
  EXPECT_EQ(back.intrinsics.width, 640);
  EXPECT_GT(back.cloud_C.CountValid(), 100000u);
  // Usage errors exit with 2, run-time errors with 1.
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " snapshot > /dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(
      WEXITSTATUS(std::system((bin + " snapshot --bogus 1 --out x > /dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system(
                (bin + " snapshot --scene /nonexistent.json --out x > /dev/null 2>&1").c_str())),
            1);
}

// Issue 13, item 4: `tandem segment` reads the GrabCut benchmark's BMP images (7 of its 34) and
// segments them with the benchmark's rectangle: the mask matches the labelled banana.
TEST(SegmentCommand, AcceptsABmpImageAndSegmentsIt) {
  const fs::path data = fs::path(TANDEM_SHARED_DATA_DIR) / "grabcut-msrc";
  if (!fs::exists(data / "images/banana2.bmp")) GTEST_SKIP() << "no GrabCut data";
  const fs::path out = tandem::testing::UniqueTempDir("ws_segment_bmp");
  const std::string bin = TANDEM_BIN;
  const std::string cmd = bin + " segment --color " + (data / "images/banana2.bmp").string() +
                          " --rect 20,53,581,396 --out " + (out / "mask.png").string() + " > " +
                          (out / "stdout.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Image<uint8_t> mask = DecodePng(ReadFileBytes(out / "mask.png"));
  const Image<uint8_t> truth = DecodePng(ReadFileBytes(data / "gt/banana2.png"));
  ASSERT_EQ(mask.width(), truth.width());
  ASSERT_EQ(mask.height(), truth.height());
  EXPECT_GT(perception::MaskIoU(mask, truth), 0.8);  // the 128 band unscored
  // A file that is no image: exit 1 with the file named.
  WriteFileText(out / "bad.bmp", "BM not a bitmap");
  const std::string bad = bin + " segment --color " + (out / "bad.bmp").string() +
                          " --rect 1,1,5,5 --out " + (out / "m2.png").string() + " > " +
                          (out / "err.txt").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
  std::ifstream err(out / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("bad.bmp"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out / "m2.png"));
}

}  // namespace
}  // namespace tandem::app

namespace tandem::app {
namespace {

// `tandem robot` on each real robot of shared/data: loads with all meshes, prints its
// joints, and renders a picture with the robot in it (not a blank background).
TEST(RobotCommand, RealRobotsLoadAndRender) {
  const fs::path data = fs::path(TANDEM_SHARED_DATA_DIR) / "robots-example-robot-data";
  const fs::path out = tandem::testing::UniqueTempDir("ws_robots");
  const std::vector<std::pair<std::string, std::string>> robots = {
      {"panda", "robots/panda_description/urdf/panda.urdf"},
      {"ur5", "robots/ur_description/urdf/ur5_robot.urdf"},
      {"pr2", "robots/pr2_description/urdf/pr2.urdf"},
      {"jaco", "robots/kinova_description/robots/kinova.urdf"}};
  for (const auto& [name, urdf] : robots) {
    const fs::path png = out / (name + ".png");
    const std::string cmd = std::string(TANDEM_BIN) + " robot " + (data / urdf).string() +
                            " --strict --package example-robot-data=" + data.string() +
                            " --render " + png.string() + " --width 320 --height 240 > " +
                            (out / (name + ".txt")).string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << name << ": " << cmd;
    const ImageRgb8 img = ReadColorImage(png);
    ASSERT_EQ(img.width(), 320);
    // The background is one flat color; the robot covers a good share of the frame.
    const uint8_t* bg = img.data();
    int robot_pixels = 0;
    for (int i = 0; i < img.width() * img.height(); ++i) {
      const uint8_t* p = img.data() + 3 * i;
      robot_pixels +=
          (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2])) > 12;
    }
    EXPECT_GT(robot_pixels, img.width() * img.height() / 20) << name;
    std::ifstream txt(out / (name + ".txt"));
    const std::string listing((std::istreambuf_iterator<char>(txt)),
                              std::istreambuf_iterator<char>());
    EXPECT_NE(listing.find("joints:"), std::string::npos) << listing;
    EXPECT_EQ(listing.find("warning:"), std::string::npos) << listing;
  }
}

}  // namespace
}  // namespace tandem::app

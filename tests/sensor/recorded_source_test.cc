#include "sensor/recorded_source.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "../test_utilities/errors.h"
#include "../test_utilities/temp_dir.h"
#include "common/image_io.h"
#include "sensor/snapshot_io.h"

namespace tandem::sensor {
namespace {
namespace fs = std::filesystem;

const fs::path kData = TANDEM_SHARED_DATA_DIR;

// A fresh folder per test, removed afterwards.
using TempDir = tandem::testing::ScopedTempDir;

using tandem::testing::ErrorOf;

// Distinct colours in the image: a blank or constant image has one.
size_t DistinctColors(const ImageRgb8& c) {
  std::set<uint32_t> s;
  for (size_t i = 0; i < c.size(); i += 3) {
    s.insert((uint32_t{c.data()[i]} << 16) | (c.data()[i + 1] << 8) | c.data()[i + 2]);
  }
  return s.size();
}

void ExpectKinectLike(const Snapshot& s) {
  EXPECT_EQ(s.intrinsics.width, 640);
  EXPECT_EQ(s.intrinsics.height, 480);
  EXPECT_NEAR(s.intrinsics.fx_px, 525, 30);
  EXPECT_NEAR(s.intrinsics.fy_px, 525, 30);
  EXPECT_NEAR(s.intrinsics.cx_px, 320, 20);
  EXPECT_NEAR(s.intrinsics.cy_px, 240, 20);
  EXPECT_GT(DistinctColors(s.color), 1000u);
  ASSERT_EQ(s.depth_m.width(), 640);
  ASSERT_EQ(s.cloud_C.points.size(), 640u * 480u);
  size_t valid = 0;
  for (size_t i = 0; i < s.depth_m.size(); ++i) {
    const float z = s.depth_m.data()[i];
    if (z == 0) {
      continue;
    }
    ++valid;
    ASSERT_GT(z, 0.3f);
    ASSERT_LT(z, 10.0f);
    ASSERT_EQ(z, s.cloud_C.points[i].z);  // depth is the cloud's z
  }
  EXPECT_GT(valid, 640u * 480u / 2);
}

TEST(LoadOrganizedPcd, KinectRgbaCloud) {
  const auto t0 = std::chrono::steady_clock::now();
  const Snapshot s =
      LoadOrganizedPcd(kData / "pcl-organized-rgbd/milk_cartoon_all_small_clorox.pcd");
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "LoadOrganizedPcd milk_cartoon (640x480 binary_compressed): %.1f ms, fx %.2f fy %.2f "
      "cx %.2f cy %.2f\n",
      ms, s.intrinsics.fx_px, s.intrinsics.fy_px, s.intrinsics.cx_px, s.intrinsics.cy_px);
  ExpectKinectLike(s);
  EXPECT_NE(s.source.find("milk_cartoon_all_small_clorox.pcd"), std::string::npos);
  EXPECT_FALSE(s.labels.has_value());
  EXPECT_TRUE(s.X_WC.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(LoadOrganizedPcd, KinectRgbFloatCloud) {
  const Snapshot s = LoadOrganizedPcd(kData / "pcl-organized-rgbd/region_growing_rgb_tutorial.pcd");
  ExpectKinectLike(s);
}

TEST(LoadOrganizedPcd, FitIsExactOnKinectData) {
  const Snapshot s =
      LoadOrganizedPcd(kData / "pcl-organized-rgbd/milk_cartoon_all_small_clorox.pcd");
  const IntrinsicsFit fit = FitIntrinsics(s.cloud_C);
  EXPECT_LT(fit.rms_residual_px, 0.05);
  EXPECT_GT(fit.points_used, 100000u);
}

TEST(LoadOrganizedPcd, MosdLabelsCarriedThrough) {
  const Snapshot s = LoadOrganizedPcd(kData / "mosd-tabletop/test0.pcd");
  ASSERT_TRUE(s.labels.has_value());
  std::set<uint16_t> ids(s.labels->vector().begin(), s.labels->vector().end());
  EXPECT_GE(ids.size(), 3u);  // invalid (0), table, two boxes
  for (uint16_t id : ids) {
    if (id != 0) {
      EXPECT_EQ(s.label_names.at(id), "label_" + std::to_string(id));
    }
  }
}

TEST(LoadOrganizedPcd, ErrorsNameTheFile) {
  const fs::path unorganized = kData / "mosd-tabletop/test43.pcd";
  const std::string e1 = ErrorOf([&] { LoadOrganizedPcd(unorganized); });
  EXPECT_NE(e1.find("test43.pcd"), std::string::npos) << e1;
  EXPECT_NE(e1.find("unorganized"), std::string::npos) << e1;
  const std::string e2 = ErrorOf([&] { LoadOrganizedPcd("/nonexistent/frame.pcd"); });
  EXPECT_NE(e2.find("/nonexistent/frame.pcd"), std::string::npos) << e2;
  const std::string e3 =
      ErrorOf([&] { LoadOrganizedPcd(kData / "pcl-organized-rgbd/models/milk.pcd"); });
  EXPECT_NE(e3.find("unorganized"), std::string::npos) << e3;
}

TEST(LoadOrganizedPcd, MissingXyzFieldNamed) {
  TempDir dir;
  const fs::path p = dir.path() / "no_z.pcd";
  WriteFileText(p, R"(# .PCD v0.7
VERSION 0.7
FIELDS x y
SIZE 4 4
TYPE F F
COUNT 1 1
WIDTH 2
HEIGHT 2
VIEWPOINT 0 0 0 1 0 0 0
POINTS 4
DATA ascii
0 0
1 0
0 1
1 1
)");
  const std::string e = ErrorOf([&] { LoadOrganizedPcd(p); });
  EXPECT_NE(e.find("no_z.pcd"), std::string::npos) << e;
  EXPECT_NE(e.find("\"z\""), std::string::npos) << e;
}

TEST(RecordedSource, MosdFolderSkipsUnorganizedAndCycles) {
  RecordedSource source(kData / "mosd-tabletop");
  EXPECT_EQ(source.frame_count(), 12u);
  ASSERT_EQ(source.skipped().size(), 1u);
  EXPECT_NE(source.skipped()[0].find("test43.pcd"), std::string::npos);
  const Snapshot first = source.Next();
  EXPECT_GT(first.time_unix_ms, 0);
  for (size_t i = 1; i < source.frame_count(); ++i) {
    source.Next();
  }
  const Snapshot again = source.Next();  // wrapped around
  EXPECT_EQ(again.source, first.source);
  EXPECT_THROW(source.Load(12), std::out_of_range);
}

// color PNG + 16-bit depth PNG (mm) + intrinsics JSON, as a recorder writes them.
void WriteTriplet(const fs::path& dir, const std::string& stem, int w, int h) {
  ImageRgb8 color(w, h, 3);
  ImageU16 depth(w, h, 1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      color.at(u, v, 0) = static_cast<uint8_t>(8 * u);
      color.at(u, v, 1) = static_cast<uint8_t>(8 * v);
      depth.at(u, v) = static_cast<uint16_t>(u == 0 ? 0 : 1000 + 10 * u + v);
    }
  }
  WriteFileBytes(dir / (stem + "_color.png"), EncodePng(color));
  WriteFileBytes(dir / (stem + "_depth.png"), EncodePng16(depth));
  WriteFileText(dir / (stem + "_intrinsics.json"), R"({"width": 32, "height": 24,
    "fx_px": 30.0, "fy_px": 31.0, "cx_px": 15.5, "cy_px": 11.5,
    "X_WC": {"xyz": [1, 2, 3], "quat_wxyz": [0, 0, 0, 1]}})");
}

TEST(LoadRgbdFrame, ReadsTripletWithPose) {
  TempDir dir;
  WriteTriplet(dir.path(), "f0", 32, 24);
  const fs::path& d = dir.path();
  const Snapshot s =
      LoadRgbdFrame(d / "f0_color.png", d / "f0_depth.png", d / "f0_intrinsics.json");
  EXPECT_EQ(s.intrinsics.fy_px, 31.0);
  EXPECT_FLOAT_EQ(s.depth_m.at(5, 7), 1.057f);
  EXPECT_EQ(s.depth_m.at(0, 7), 0.0f);
  EXPECT_FALSE(s.cloud_C.at(0, 7).valid());
  EXPECT_EQ(s.color.at(3, 2, 0), 24);
  EXPECT_TRUE(s.X_WC.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(s.X_WC.linear().isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  RecordedSource source(d);
  EXPECT_EQ(source.frame_count(), 1u);
  EXPECT_EQ(source.frames()[0].name, "f0");
}

TEST(LoadRgbdFrame, BadInputsNameFileAndField) {
  TempDir dir;
  const fs::path& d = dir.path();
  WriteTriplet(d, "f0", 32, 24);
  WriteTriplet(d, "big", 40, 24);  // images disagree with their 32x24 intrinsics
  const std::string e1 = ErrorOf(
      [&] { LoadRgbdFrame(d / "big_color.png", d / "big_depth.png", d / "f0_intrinsics.json"); });
  EXPECT_NE(e1.find("big_color.png: image is 40x24"), std::string::npos) << e1;
  const std::string e2 = ErrorOf([&] {
    LoadRgbdFrame(d / "f0_color.png", d / "missing_depth.png", d / "f0_intrinsics.json");
  });
  EXPECT_NE(e2.find("missing_depth.png"), std::string::npos) << e2;
  WriteFileText(d / "bad.json",
                R"({"width": 32, "height": 24, "fx_px": 30, "cx_px": 1, "cy_px": 1})");
  const std::string e3 =
      ErrorOf([&] { LoadRgbdFrame(d / "f0_color.png", d / "f0_depth.png", d / "bad.json"); });
  EXPECT_NE(e3.find("bad.json: field \"fy_px\" is missing"), std::string::npos) << e3;
  // An 8-bit PNG where 16-bit depth is expected.
  const std::string e4 = ErrorOf(
      [&] { LoadRgbdFrame(d / "f0_color.png", d / "f0_color.png", d / "f0_intrinsics.json"); });
  EXPECT_NE(e4.find("f0_color.png"), std::string::npos) << e4;
  EXPECT_NE(e4.find("16-bit"), std::string::npos) << e4;
  const std::string e5 = ErrorOf([&] { RecordedSource source(d / "nothing_here"); });
  EXPECT_NE(e5.find("nothing_here"), std::string::npos) << e5;
}

TEST(RecordedSource, ReplaysWrittenSnapshotFolders) {
  TempDir dir;
  Snapshot s = LoadOrganizedPcd(kData / "pcl-organized-rgbd/region_growing_rgb_tutorial.pcd");
  s.id = "snap-1";
  WriteSnapshotFiles(s, dir.path() / "snap-1", {.write_cloud = false});
  RecordedSource source(dir.path());
  ASSERT_EQ(source.frame_count(), 1u);
  const Snapshot r = source.Load(0);
  EXPECT_EQ(r.color.vector(), s.color.vector());
  EXPECT_NEAR(r.intrinsics.fx_px, s.intrinsics.fx_px, 1e-9);
  for (size_t i = 0; i < s.depth_m.size(); i += 97) {
    ASSERT_NEAR(r.depth_m.data()[i], s.depth_m.data()[i], 0.0005);  // millimetre PNG
  }
}

}  // namespace
}  // namespace tandem::sensor

#include "sensor/snapshot_io.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "../test_utilities/temp_dir.h"
#include "common/image_io.h"

namespace tandem::sensor {
namespace {
namespace fs = std::filesystem;

using TempDir = tandem::testing::ScopedTempDir;

// A 40x30 snapshot with varied color, depth (with holes), labels and a non-trivial pose.
Snapshot MakeSnapshot() {
  Snapshot s;
  s.id = "snap-000007";
  s.time_unix_ms = 1700000000123;
  s.source = "sim";
  s.intrinsics.width = 40;
  s.intrinsics.height = 30;
  s.intrinsics.fx_px = 36.5;
  s.intrinsics.fy_px = 36.25;
  s.intrinsics.cx_px = 19.5;
  s.intrinsics.cy_px = 14.5;
  s.X_WC.translation() = Eigen::Vector3d(0.1, -0.2, 1.3);
  s.X_WC.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.color.Resize(40, 30, 3);
  s.depth_m.Resize(40, 30, 1);
  s.labels.emplace(40, 30, 1);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      s.color.at(u, v, 0) = static_cast<uint8_t>(6 * u);
      s.color.at(u, v, 1) = static_cast<uint8_t>(8 * v);
      s.color.at(u, v, 2) = static_cast<uint8_t>(u * v);
      s.depth_m.at(u, v) = (u + v) % 7 == 0 ? 0.0f : 0.5f + 0.01234f * u + 0.0031f * v;
      s.labels->at(u, v) = static_cast<uint16_t>(u < 20 ? 0 : 1 + v / 10);
    }
  }
  s.label_names = {"", "bowl", "cup", "wine_glass"};
  BuildOrganizedCloud(s.color, s.depth_m, s.intrinsics, s.cloud_C);
  return s;
}

TEST(SnapshotFiles, RoundTrip) {
  TempDir dir;
  const Snapshot s = MakeSnapshot();
  WriteSnapshotFiles(s, dir.path());
  for (const char* f : {"color.png", "depth.png", "depth_color.png", "labels.png", "labels16.png",
                        "cloud.pcd", "snapshot.json"}) {
    EXPECT_TRUE(fs::is_regular_file(dir.path() / f)) << f;
  }
  const Snapshot r = ReadSnapshotFiles(dir.path());
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(r.time_unix_ms, s.time_unix_ms);
  EXPECT_EQ(r.source, s.source);
  EXPECT_EQ(r.intrinsics.fx_px, s.intrinsics.fx_px);
  EXPECT_EQ(r.intrinsics.cy_px, s.intrinsics.cy_px);
  EXPECT_TRUE(r.X_WC.isApprox(s.X_WC, 1e-12));
  EXPECT_EQ(r.color.vector(), s.color.vector());
  EXPECT_EQ(r.depth_m.vector(), s.depth_m.vector());  // exact, from cloud.pcd
  ASSERT_TRUE(r.labels.has_value());
  EXPECT_EQ(r.labels->vector(), s.labels->vector());
  EXPECT_EQ(r.label_names, s.label_names);
  EXPECT_EQ(r.cloud_C.CountValid(), s.cloud_C.CountValid());
  // depth.png holds millimetres.
  const ImageU16 mm = DecodePng16(ReadFileBytes(dir.path() / "depth.png"));
  EXPECT_EQ(mm.at(3, 2), static_cast<uint16_t>(std::lround(s.depth_m.at(3, 2) * 1000)));
  EXPECT_EQ(mm.at(0, 0), 0);
  // depth_color.png is black where depth is missing and coloured elsewhere.
  const Image<uint8_t> dc = DecodePng(ReadFileBytes(dir.path() / "depth_color.png"));
  EXPECT_EQ(dc.at(0, 0, 0) + dc.at(0, 0, 1) + dc.at(0, 0, 2), 0);
  EXPECT_GT(dc.at(3, 2, 0) + dc.at(3, 2, 1) + dc.at(3, 2, 2), 0);
}

TEST(SnapshotFiles, RoundTripWithoutCloudKeepsMillimetres) {
  TempDir dir;
  Snapshot s = MakeSnapshot();
  s.labels.reset();
  s.label_names.clear();
  WriteSnapshotFiles(s, dir.path(), {.write_cloud = false});
  EXPECT_FALSE(fs::exists(dir.path() / "cloud.pcd"));
  EXPECT_FALSE(fs::exists(dir.path() / "labels.png"));
  const Snapshot r = ReadSnapshotFiles(dir.path());
  EXPECT_FALSE(r.labels.has_value());
  for (size_t i = 0; i < s.depth_m.size(); ++i) {
    ASSERT_NEAR(r.depth_m.data()[i], s.depth_m.data()[i], 0.0005 + 1e-6);
  }
  EXPECT_EQ(r.cloud_C.CountValid(), s.cloud_C.CountValid());
}

TEST(EncodeCloudPcd, PclReadsSamePoints) {
  TempDir dir;
  fs::create_directories(dir.path());
  const Snapshot s = MakeSnapshot();
  const fs::path p = dir.path() / "cloud.pcd";
  WriteFileBytes(p, EncodeCloudPcd(s));
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(p.string(), cloud), 0);
  ASSERT_EQ(cloud.width, 40u);
  ASSERT_EQ(cloud.height, 30u);
  EXPECT_FALSE(cloud.is_dense);  // it has NaN points
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      const pcl::PointXYZRGB& q = cloud.at(u, v);
      const PointXyzRgb& e = s.cloud_C.at(u, v);
      if (!e.valid()) {
        ASSERT_TRUE(std::isnan(q.z)) << u << "," << v;
        continue;
      }
      ASSERT_EQ(q.x, e.x);
      ASSERT_EQ(q.y, e.y);
      ASSERT_EQ(q.z, e.z);
      ASSERT_EQ(q.r, e.r);
      ASSERT_EQ(q.g, e.g);
      ASSERT_EQ(q.b, e.b);
    }
  }
}

TEST(SnapshotFiles, BadInputsNameTheFile) {
  TempDir dir;
  try {
    ReadSnapshotFiles(dir.path());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("snapshot.json"), std::string::npos) << e.what();
  }
  Snapshot s = MakeSnapshot();
  s.depth_m.Resize(41, 30, 1);
  try {
    WriteSnapshotFiles(s, dir.path());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth_m is 41x30"), std::string::npos) << e.what();
  }
  // A color.png of the wrong size in an otherwise good folder.
  WriteSnapshotFiles(MakeSnapshot(), dir.path());
  WriteFileBytes(dir.path() / "color.png", EncodePng(ImageRgb8(8, 8, 3)));
  try {
    ReadSnapshotFiles(dir.path());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("color.png: is 8x8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::sensor

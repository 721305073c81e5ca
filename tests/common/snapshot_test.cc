#include "common/snapshot.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace tandem {
namespace {

CameraIntrinsics Small() {
  CameraIntrinsics k;
  k.width = 4;
  k.height = 3;
  k.fx_px = 100;
  k.fy_px = 110;
  k.cx_px = 1.5;
  k.cy_px = 1.0;
  return k;
}

TEST(BuildOrganizedCloud, BackprojectsAndMarksMissing) {
  const CameraIntrinsics k = Small();
  ImageRgb8 color(4, 3, 3);
  DepthImage depth(4, 3, 1, 2.0f);
  depth.at(3, 2) = 0.0f;
  color.at(1, 2, 0) = 200;
  color.at(1, 2, 2) = 7;
  OrganizedCloud cloud;
  BuildOrganizedCloud(color, depth, k, cloud);
  ASSERT_EQ(cloud.width, 4);
  ASSERT_EQ(cloud.height, 3);
  const PointXyzRgb& p = cloud.at(1, 2);
  EXPECT_FLOAT_EQ(p.x, (1 - 1.5f) * 2.0f / 100);
  EXPECT_FLOAT_EQ(p.y, (2 - 1.0f) * 2.0f / 110);
  EXPECT_FLOAT_EQ(p.z, 2.0f);
  EXPECT_EQ(p.r, 200);
  EXPECT_EQ(p.b, 7);
  EXPECT_FALSE(cloud.at(3, 2).valid());
  EXPECT_EQ(cloud.CountValid(), 11u);
  // Projecting back lands on the pixel.
  const Eigen::Vector2d uv = k.Project(Eigen::Vector3d(p.x, p.y, p.z));
  EXPECT_NEAR(uv.x(), 1.0, 1e-5);
  EXPECT_NEAR(uv.y(), 2.0, 1e-5);
}

TEST(BuildOrganizedCloud, ReusesBuffer) {
  const CameraIntrinsics k = Small();
  ImageRgb8 color(4, 3, 3);
  DepthImage depth(4, 3, 1, 1.0f);
  OrganizedCloud cloud;
  BuildOrganizedCloud(color, depth, k, cloud);
  const PointXyzRgb* buffer = cloud.points.data();
  depth.at(0, 0) = 0.0f;
  BuildOrganizedCloud(color, depth, k, cloud);
  EXPECT_EQ(cloud.points.data(), buffer);
  EXPECT_FALSE(cloud.at(0, 0).valid());
}

TEST(BuildOrganizedCloud, SizeMismatchThrows) {
  OrganizedCloud cloud;
  try {
    BuildOrganizedCloud(ImageRgb8(4, 3, 3), DepthImage(5, 3, 1), Small(), cloud);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth_m is 5x3x1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem

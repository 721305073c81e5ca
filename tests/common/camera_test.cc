#include "common/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tandem {
namespace {

TEST(CameraIntrinsics, KinectLikeFromFov) {
  const auto k = CameraIntrinsics::FromHorizontalFov(640, 480, 58.0 * M_PI / 180);
  // 320 / tan(29 deg) = 577.29 px: the Kinect's well-known ~575-585 px focal length.
  EXPECT_NEAR(k.fx_px, 577.29, 0.01);
  EXPECT_DOUBLE_EQ(k.fx_px, k.fy_px);
  EXPECT_DOUBLE_EQ(k.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 239.5);
  EXPECT_NEAR(k.fov_x_rad(), 58.0 * M_PI / 180, 1e-12);
}

TEST(CameraIntrinsics, ProjectBackprojectRoundTrip) {
  const auto k = CameraIntrinsics::FromHorizontalFov(640, 480, 1.0);
  const Eigen::Vector3d p = k.Backproject(100.25, 400.5, 2.5);
  const Eigen::Vector2d uv = k.Project(p);
  EXPECT_NEAR(uv.x(), 100.25, 1e-9);
  EXPECT_NEAR(uv.y(), 400.5, 1e-9);
  EXPECT_DOUBLE_EQ(p.z(), 2.5);
}

TEST(CameraIntrinsics, ValidateNamesTheField) {
  CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, 1.0);
  k.fy_px = -1;
  try {
    k.Validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fy_px"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CameraIntrinsics::FromHorizontalFov(0, 480, 1.0), std::invalid_argument);
  EXPECT_THROW(CameraIntrinsics::FromHorizontalFov(640, 480, 4.0), std::invalid_argument);
}

TEST(LookAt, OpticalAxisPointsAtTarget) {
  const Eigen::Vector3d eye(1, 2, 3), target(2, 2, 3);
  const Eigen::Isometry3d X_WC = LookAt(eye, target);
  EXPECT_TRUE(X_WC.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  // Image y (down) points against world up.
  EXPECT_NEAR(X_WC.linear().col(1).dot(Eigen::Vector3d::UnitZ()), -1.0, 1e-12);
  // Right-handed rotation.
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, 1e-12);
  EXPECT_THROW(LookAt(eye, eye), std::invalid_argument);
}

TEST(OrbitPose, DistanceAndElevation) {
  const Eigen::Vector3d target(0.5, 0, 0.75);
  const Eigen::Isometry3d X_WC = OrbitPose(target, M_PI / 2, M_PI / 6, 2.0);
  EXPECT_NEAR((X_WC.translation() - target).norm(), 2.0, 1e-12);
  EXPECT_NEAR(X_WC.translation().z() - target.z(), 2.0 * std::sin(M_PI / 6), 1e-12);
  EXPECT_THROW(OrbitPose(target, 0, M_PI / 2, 2.0), std::invalid_argument);
  EXPECT_THROW(OrbitPose(target, 0, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tandem

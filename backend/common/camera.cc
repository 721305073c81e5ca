#include "common/camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem {

CameraIntrinsics CameraIntrinsics::FromHorizontalFov(int width, int height, double fov_x_rad) {
  if (!(fov_x_rad > 0 && fov_x_rad < M_PI)) {
    throw std::invalid_argument("fov_x_rad must be in (0, pi), got " + std::to_string(fov_x_rad));
  }
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx_px = k.fy_px = 0.5 * width / std::tan(0.5 * fov_x_rad);
  k.cx_px = 0.5 * (width - 1);
  k.cy_px = 0.5 * (height - 1);
  k.Validate();
  return k;
}

void CameraIntrinsics::Validate() const {
  auto fail = [](const char* field, double value, const char* limit) {
    throw std::invalid_argument(std::string("intrinsics.") + field + " = " + std::to_string(value) +
                                " is out of range (" + limit + ")");
  };
  if (width < 1 || width > 8192) fail("width", width, "1..8192");
  if (height < 1 || height > 8192) fail("height", height, "1..8192");
  if (!(fx_px > 0) || !std::isfinite(fx_px)) fail("fx_px", fx_px, "> 0");
  if (!(fy_px > 0) || !std::isfinite(fy_px)) fail("fy_px", fy_px, "> 0");
  if (!std::isfinite(cx_px)) fail("cx_px", cx_px, "finite");
  if (!std::isfinite(cy_px)) fail("cy_px", cy_px, "finite");
}

double CameraIntrinsics::fov_x_rad() const { return 2 * std::atan(0.5 * width / fx_px); }
double CameraIntrinsics::fov_y_rad() const { return 2 * std::atan(0.5 * height / fy_px); }

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& up_W) {
  const Eigen::Vector3d forward = target_W - eye_W;
  if (forward.norm() < 1e-9) throw std::invalid_argument("LookAt: eye and target coincide");
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d x = z.cross(up_W);  // image right = forward x up for a y-down image
  if (x.norm() < 1e-9) throw std::invalid_argument("LookAt: view direction parallel to up");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye_W;
  return X_WC;
}

Eigen::Isometry3d OrbitPose(const Eigen::Vector3d& target_W, double azimuth_rad,
                            double elevation_rad, double distance_m) {
  if (!(distance_m > 0)) throw std::invalid_argument("distance_m must be > 0");
  if (!(std::abs(elevation_rad) < M_PI / 2)) {
    throw std::invalid_argument("elevation_rad must be in (-pi/2, pi/2)");
  }
  const Eigen::Vector3d offset(std::cos(elevation_rad) * std::cos(azimuth_rad),
                               std::cos(elevation_rad) * std::sin(azimuth_rad),
                               std::sin(elevation_rad));
  return LookAt(target_W + distance_m * offset, target_W);
}

}  // namespace tandem

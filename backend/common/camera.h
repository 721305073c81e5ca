#pragma once
/** @file Pinhole intrinsics and frame conventions for cameras. */

#include <Eigen/Geometry>

namespace tandem {

/**
 * Pinhole intrinsics of an image of width x height pixels.
 *
 * Frame convention (as ROS optical frames): camera frame C has x right, y down and z forward
 * along the optical axis; pixel (u, v) = (fx * x / z + cx, fy * y / z + cy) with u the
 * column, v the row, and pixel centers at integer coordinates.
 */
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx_px = 0;
  double fy_px = 0;
  double cx_px = 0;
  double cy_px = 0;

  /**
   * Square pixels, principal point at the center, horizontal field of view fov_x_rad.
   * Throws std::invalid_argument if a size is not positive or the fov is outside (0, pi).
   */
  static CameraIntrinsics FromHorizontalFov(int width, int height, double fov_x_rad);

  /** Throws std::invalid_argument naming the first field that is out of range. */
  void Validate() const;

  double fov_x_rad() const;
  double fov_y_rad() const;

  /** Back-projects pixel (u, v) at depth z_m to a point p_CP in the camera frame. */
  Eigen::Vector3d Backproject(double u, double v, double z_m) const {
    return {(u - cx_px) * z_m / fx_px, (v - cy_px) * z_m / fy_px, z_m};
  }
  /** Projects p_CP (z > 0) to pixel coordinates. */
  Eigen::Vector2d Project(const Eigen::Vector3d& p_CP) const {
    return {fx_px * p_CP.x() / p_CP.z() + cx_px, fy_px * p_CP.y() / p_CP.z() + cy_px};
  }
};

/** A camera: intrinsics plus the pose X_WC of its optical frame in the world. */
struct CameraView {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  double near_m = 0.05;
  double far_m = 20.0;
};

/**
 * Pose of an optical frame at `eye_W` looking at `target_W`, with image "up" as close to
 * `up_W` as possible. Throws std::invalid_argument if eye and target coincide or the view
 * direction is parallel to up.
 */
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& up_W = Eigen::Vector3d::UnitZ());

/**
 * Pose of an orbit camera around `target_W`: azimuth about world z from +x (rad),
 * elevation above the xy plane (rad), distance (m). Throws std::invalid_argument for a
 * non-positive distance or |elevation| >= pi/2.
 */
Eigen::Isometry3d OrbitPose(const Eigen::Vector3d& target_W, double azimuth_rad,
                            double elevation_rad, double distance_m);

}  // namespace tandem

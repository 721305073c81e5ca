#pragma once
/**
 * @file An oriented box (a pose and half extents) and spheres that cover one: the robot's
 * body for the world model's self-filter and its distance checks.
 */

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace tandem {

struct OrientedBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< center and axes, world
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
  /** Whether p_W lies inside (the boundary counts). */
  bool Contains(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p = X_WB.inverse() * p_W;
    return (p.cwiseAbs().array() <= half_extents_m.array()).all();
  }
};

struct Sphere {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  double radius_m = 0;
};

/**
 * Spheres along the box's longest axis whose union covers it: each covers a slab of the box
 * as long as the box is thick, radius the slab's half diagonal.
 */
inline std::vector<Sphere> CoveringSpheres(const OrientedBox& box) {
  const Eigen::Vector3d& h = box.half_extents_m;
  int axis = 0;
  h.maxCoeff(&axis);
  const double along = h[axis];
  const double a = h[(axis + 1) % 3], b = h[(axis + 2) % 3];
  const double slab = std::max(2 * std::max(a, b), 1e-3);  // length of one sphere's slab
  const int n = std::max(1, static_cast<int>(std::ceil(2 * along / slab)));
  const double step = 2 * along / n;
  const double radius = std::sqrt(0.25 * step * step + a * a + b * b);
  std::vector<Sphere> out;
  out.reserve(n);
  const Eigen::Vector3d dir = box.X_WB.linear().col(axis);
  for (int i = 0; i < n; ++i) {
    const double t = -along + (i + 0.5) * step;
    out.push_back({box.X_WB.translation() + t * dir, radius});
  }
  return out;
}

}  // namespace tandem

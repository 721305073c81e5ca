#pragma once
/** @file An oriented box: a pose (its center and axes) and half extents. */

#include <Eigen/Geometry>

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

}  // namespace tandem

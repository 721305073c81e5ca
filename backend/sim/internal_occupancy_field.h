#pragma once
/**
 * @file A distance field over occupied voxels for CollisionChecker::SetOccupancy: a dense grid
 * (the voxels' bounds grown by the reach of the largest query) holding each cell's distance to
 * the nearest occupied voxel centre (exact Euclidean distance transform, separable). Spheres
 * are then checked in O(1) each. Private to tandem_sim.
 */

#include <Eigen/Core>
#include <vector>

namespace tandem::sim::internal {

class OccupancyField {
 public:
  /** Empty: nothing is occupied. */
  OccupancyField() = default;
  /** Voxel centres of side voxel_m (> 0); distances are exact up to reach_m past the voxels. */
  OccupancyField(const std::vector<Eigen::Vector3d>& centers_W, double voxel_m, double reach_m);

  /**
   * Whether a sphere comes within its radius plus padding of an occupied voxel (a cube of side
   * voxel_m): the distance from the cell holding its centre to the nearest voxel centre, less
   * one voxel (the cube's extent and the cell's), against radius + padding.
   */
  bool Hits(const Eigen::Vector3d& c_W, double radius_m) const;
  bool empty() const { return n_.prod() == 0; }

 private:
  double voxel_m_ = 0;
  Eigen::Vector3d origin_W_ = Eigen::Vector3d::Zero();  ///< centre of cell (0, 0, 0)
  Eigen::Vector3i n_ = Eigen::Vector3i::Zero();
  std::vector<float> dist_m_;  ///< n_.x() fastest
};

}  // namespace tandem::sim::internal

#pragma once
/**
 * @file A compliant action's target from an object's 3D points standing on the support (paper
 * 001: where no facet isolates the object, the operator points and the robot takes the points
 * there). Used by the clearing task's uncovered objects and the grasp trials' targets.
 */

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "perception/facets.h"

namespace tandem::perception {

struct PointsTarget {
  /** The points' centroid raised to the highest point's height above the support. */
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  /** Their principal axis in the support plane (unit). */
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();
  double top_height_m = 0;  ///< the highest point above the support
  double width_m = 0;       ///< their extent across the axis, in the plane, clamped to 0.3 m
};

/** The target of `points_W`; nullopt for fewer than min_points. */
std::optional<PointsTarget> TargetFromPoints(const std::vector<Eigen::Vector3d>& points_W,
                                             const SupportSurface& support, int min_points = 12);

}  // namespace tandem::perception

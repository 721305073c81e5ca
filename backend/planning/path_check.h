#pragma once
/** @file Dense re-checking of a joint-space path, independent of the planner's resolution. */

#include <optional>
#include <vector>

#include "planning/joint_space.h"

namespace tandem::planning {

/** Where a densely checked path first fails. */
struct PathViolation {
  /** Segment index (from waypoint `segment` to `segment + 1`). */
  int segment = 0;
  /** Fraction along that segment, 0..1. */
  double fraction = 0;
  /** The failing state. */
  std::vector<double> q;
};

/**
 * Checks every waypoint and states along each straight segment no further apart than
 * `max_step` (Euclidean joint-space distance, rad; > 0). Returns the first failing state,
 * or nullopt when the whole path is valid. Throws std::invalid_argument for a bad step.
 */
std::optional<PathViolation> DenselyCheck(const std::vector<std::vector<double>>& path,
                                          const ValidityFn& validity, double max_step);

}  // namespace tandem::planning

#pragma once
/** @file Joint-space motion planning with OMPL and an injected validity check. */

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "planning/joint_space.h"

namespace tandem::planning {

/** Outcome of PlanJointPath (OMPL's PlannerStatus, folded to what a caller acts on). */
enum class PlanStatus {
  kSolved,        ///< an exact solution, checked at the motion resolution
  kTimeout,       ///< the time budget ran out without a solution
  kInvalidStart,  ///< the start is out of bounds or fails the validity check
  kInvalidGoal,   ///< the goal is out of bounds or fails the validity check
  kNoSolution,    ///< the planner gave up (e.g. exhausted) before the time budget
  kCancelled,     ///< the cancel token fired
};

/** Name of a status for messages and JSON ("solved", "timeout", "invalid_start", ...). */
const char* PlanStatusName(PlanStatus status);

/** Parameters of PlanJointPath. */
struct PlanParams {
  /** "RRTConnect" (default), "RRT", "PRM", "BITstar", "KPIECE1", "LazyPRM", "RRTstar". */
  std::string planner = "RRTConnect";
  /** Planning budget, s (> 0); simplification gets what is left plus simplify_time_s. */
  double timeout_s = 1.0;
  /**
   * Longest motion checked by one state, as a fraction of the space's extent (its diagonal),
   * (0, 1]. OMPL's default 0.01 lets a hand pass a 2 cm board on a 7-DOF arm; 0.005 is
   * MoveIt's default and what we use.
   */
  double longest_valid_segment_fraction = 0.005;
  /** Shortcut and smooth the path with OMPL's PathSimplifier. */
  bool simplify = true;
  /** Extra time for simplification beyond the planning budget, s (>= 0). */
  double simplify_time_s = 0.2;
  /**
   * Optimising planners (BITstar, RRTstar) return their first solution unless this is set,
   * in which case they use the whole budget to shorten the path.
   */
  bool optimize = false;
  /**
   * Seed of the plan's RNGs: the state samplers, the planner's own and the path simplifier's.
   * RRTConnect (default), RRT, RRTstar: the same query and seed give the same path whatever ran
   * before (not PRM: a second thread; nor KPIECE1, LazyPRM, BIT*: OMPL's process-wide numbers).
   * Time budgets still end a search early on a slow machine.
   */
  uint64_t seed = 0;
};

/** Result of PlanJointPath. */
struct PlanResult {
  PlanStatus status = PlanStatus::kNoSolution;
  /** Why it failed (or a summary when solved), for the operator and logs. */
  std::string reason;
  /** Waypoints in JointSpace order, start first and goal last; empty unless solved. */
  std::vector<std::vector<double>> path;
  double planning_time_s = 0;
  double simplify_time_s = 0;
  /** Waypoints before simplification. */
  int raw_waypoints = 0;
  /** Calls of the validity function. */
  long validity_checks = 0;
};

/**
 * Plans a collision-free joint-space path from `start` to `goal` (both JointSpace order) with
 * the chosen OMPL planner. Straight joint-space motions between waypoints are valid when every
 * state at the motion resolution is (DiscreteMotionValidator). `validity` is called from the
 * calling thread only. Throws std::invalid_argument for an unknown planner name, vectors of
 * the wrong size or parameters out of range; every planning outcome is a status.
 */
PlanResult PlanJointPath(const JointSpace& space, const std::vector<double>& start,
                         const std::vector<double>& goal, const ValidityFn& validity,
                         const PlanParams& params = {}, const CancelToken& cancel = {});

/**
 * Whether OMPL's motion validator at `longest_valid_segment_fraction` accepts the straight
 * motion a -> b (what a planner would accept as one edge). For tests and diagnostics.
 */
bool MotionValidAtResolution(const JointSpace& space, const std::vector<double>& a,
                             const std::vector<double>& b, const ValidityFn& validity,
                             double longest_valid_segment_fraction);

}  // namespace tandem::planning

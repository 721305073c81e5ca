#pragma once
/** @file Inverse kinematics for any URDF chain: damped least squares with joint limits. */

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "planning/kinematic_chain.h"

namespace tandem::planning {

/** Outcome of an IK query (OMPL's PlannerStatus is the model: an expected result, not a throw). */
enum class IkStatus {
  kSolved,       ///< a configuration within both tolerances (and accepted by `accept`, if given)
  kUnreachable,  ///< every seed converged or stalled outside the tolerances
  kTimeout,      ///< the time budget ran out (or the query was cancelled) before a solution
};

/** Name of a status for messages and JSON ("solved", "unreachable", "timeout"). */
const char* IkStatusName(IkStatus status);

/** Parameters of SolveIk. */
struct IkParams {
  /** Position tolerance of the tip origin, m (> 0). */
  double position_tolerance_m = 1e-4;
  /** Orientation tolerance (angle of the residual rotation), rad (> 0). */
  double rotation_tolerance_rad = 1e-3;
  /** Seeds tried: the caller's q first, then uniform random ones within the limits (>= 1). */
  int num_seeds = 20;
  /** Iterations per seed (>= 1). */
  int max_iterations = 100;
  /** Wall-clock budget of the whole query, s (> 0). */
  double timeout_s = 0.05;
  /** Meters that count as one radian of orientation error in the weighted residual (> 0). */
  double rotation_weight_m_per_rad = 0.2;
  /** Largest change of any variable in one iteration, rad or m (> 0). */
  double max_step = 0.3;
  /** Seed of the random restarts (deterministic). */
  uint64_t seed = 0;
};

/** Result of SolveIk. */
struct IkResult {
  IkStatus status = IkStatus::kUnreachable;
  /** Full position vector (model order) of the best configuration found. */
  std::vector<double> q;
  /** Residual of that configuration: tip position error, m, and rotation error, rad. */
  double position_error_m = 0;
  double rotation_error_rad = 0;
  int seeds_tried = 0;
  int iterations = 0;
};

/**
 * Finds joint positions that put the chain's tip at X_WT_target (tip frame in world W, with
 * the model's root at X_WB). Only the chain variables move; every other position keeps its
 * value in `q_seed` (full, model order). Continuous joints are wrapped to [-pi, pi], limited
 * ones kept within their limits.
 *
 * Each seed runs Levenberg-Marquardt damped least squares with the damping of Sugihara,
 * "Solvability-unconcerned inverse kinematics by the Levenberg-Marquardt method" (IEEE T-RO
 * 2011): dq = (J^T W J + (E + lambda_bar) I)^-1 J^T W e, E = e^T W e / 2, and the Jacobian
 * from the joint axes. `accept`, when given, must also hold for a solution (e.g. collision
 * free); a rejected solution counts as a failed seed.
 * Throws std::invalid_argument for a q_seed of the wrong size or a parameter out of range.
 * Thread-safe (no shared state).
 */
IkResult SolveIk(const KinematicChain& chain, const Eigen::Isometry3d& X_WT_target,
                 const std::vector<double>& q_seed, const IkParams& params = {},
                 const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity(),
                 const std::function<bool(const std::vector<double>&)>& accept = {},
                 const CancelToken& cancel = {});

}  // namespace tandem::planning

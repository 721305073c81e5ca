#pragma once
/**
 * @file Recovery motions (issue 9, item 6): what an operator needs after an e-stop or a failed
 * action, before the next one: home the arm (a planned, collision-checked motion), open or
 * close the gripper, and jog one joint slowly within its limits without colliding. Plain
 * values that the job queue and the routes pass around; PickRunner::RunMotion runs them.
 */

#include <string>

#include "task/statuses.h"

namespace tandem::task {

/** One recovery motion. */
struct MotionRequest {
  enum class Kind {
    kHome,     ///< the arm (planning joints) to the home pose, planned by OMPL
    kGripper,  ///< open (fully) or close the fingers (force-limited)
    kJog,      ///< one planning joint by `delta`, straight in joint space, slowly
  };
  Kind kind = Kind::kHome;
  /** kGripper: open (true) or close. */
  bool open = true;
  /** kJog: the joint's URDF name (one of PickRunner::JogJoints()). */
  std::string joint;
  /** kJog: how far, rad (revolute) or m (prismatic); |delta| <= MotionParams::max_jog. */
  double delta = 0;
};

/** "home", "gripper", "jog". */
const char* MotionKindName(MotionRequest::Kind kind);

/** Tuning of the recovery motions (PickRunnerParams::motion). */
struct MotionParams {
  /** Jog speed, rad/s for revolute joints and m/s for prismatic ones (> 0). */
  double jog_speed = 0.25;
  /** Largest single jog, rad (or m for prismatic joints: a tenth of it) (> 0). */
  double max_jog = 0.5;
  /**
   * A jog is collision-checked every this far along its path (rad, or a tenth in m) with the
   * planner's padding, and stops at the last free state before a collision (> 0).
   */
  double jog_check_step = 0.01;
};

/** How a recovery motion went. */
struct MotionOutcome {
  /**
   * kSuccess; kBlocked (a jog stopped short before a collision, or home found no path: the
   * arm stays where it stopped), kAtLimit (a jog clipped to the joint's limit, or already
   * there), kCancelled (the e-stop or Cancel: frozen within a tick), kInvalidRequest (the
   * field in the reason).
   */
  MotionStatus status = MotionStatus::kInvalidRequest;
  std::string reason;
  std::string kind;   ///< MotionKindName
  double moved = 0;   ///< jog: how far the joint moved, rad or m
  double plan_s = 0;  ///< wall time planning (home) or checking (jog)
  double sim_time_s = 0;
  double wall_s = 0;
  bool success() const { return status == MotionStatus::kSuccess; }
};

}  // namespace tandem::task

#pragma once
/**
 * @file Compliant actions on natural objects (paper 001, section 5): a grasp, push or pull
 * parameterised only by a target point, an axis and the support surface, run by
 * PickRunner::RunCompliant in physics with force feedback from the wrist sensor. These are
 * the plain values the job queue, the routes and the clearing task pass around.
 */

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "task/statuses.h"

namespace tandem::task {

/** What a compliant action does; facet or operator pixel, it is the same request. */
struct CompliantRequest {
  /** "grasp", "push" or "pull". */
  std::string action = "grasp";
  /** Where the palm goes: the facet's COG, or the point under the operator's pixel (world, m). */
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  /**
   * The facet's principal axis (world, unit; projected onto the support plane by the
   * controller): the grasp's fingers close across it; zero = the controller picks the axis
   * perpendicular to the line from the robot base to the target.
   */
  Eigen::Vector3d axis_W = Eigen::Vector3d::Zero();
  /** Support plane n . p + d = 0 (n up, unit): the palm stays parallel to it. */
  Eigen::Vector3d support_n_W = Eigen::Vector3d::UnitZ();
  double support_d = 0;
  /** Highest point of the facet above the support, m (the launch pose clears it). */
  double top_height_m = 0.05;
  /**
   * Grasp: the facet's width across the principal axis, m; the hand pre-shapes to it plus
   * CompliantParams::grasp_margin_m on each side. 0 = unknown: the widest pre-shape (paper
   * 001's three-finger hand opens fully; a parallel gripper opened fully in a pile lands a
   * finger on a neighbour, see CompliantParams).
   */
  double grasp_width_m = 0;
  /**
   * Push / pull: how far the hand moves parallel to the support, m; push moves away from the
   * robot base, pull toward it (paper 001, 5.2).
   */
  double push_distance_m = 0.12;
  /** Grasp: where the grasped object is dropped (a bin); none = lift and hold at the launch pose.
   */
  std::optional<Eigen::Vector3d> drop_W;
  /** Who asked: "facet:<facets id>:<k>", "pixel:<snapshot>:<u>,<v>", "clearing", "cli". */
  std::string origin;
};

/**
 * Tuning of the compliant primitives (PickRunnerParams::compliant): velocity-based
 * operational-space control of the tool frame G (damped least squares on the arm's
 * Jacobian, once per control tick) with the wrist force along the palm normal as feedback,
 * after Kazemi et al. (paper 001's [10]). The palm normal is the support's n; G's x axis
 * points along -n (into the support), its y axis is the fingers' closing direction.
 */
struct CompliantParams {
  /** Fingertips this far above top_height_m at the launch pose, m (> 0). */
  double launch_clearance_m = 0.05;
  /** G's origin lies this far inside the fingertips along x of G, m (tandem_mm's gripper). */
  double tool_tip_offset_m = 0.005;
  /** Guarded move: speed along -n, m/s, and the wrist force along n that stops it, N (> 0). */
  double approach_speed_mps = 0.03;
  double contact_force_N = 3.0;
  /** Guarded move: the fingertips may go this far below the support plane, m (>= 0). */
  double depth_limit_m = 0.01;
  /**
   * Closing: the hand is servoed along n so that the wrist force along n stays near this
   * set point, N (> 0): up when the fingertips press harder, down when they lose contact.
   */
  double force_setpoint_N = 2.0;
  /** Admittance of that servo, m/s per N, and its speed limit, m/s (> 0). */
  double admittance_mps_per_N = 0.008;
  double max_servo_speed_mps = 0.03;
  /**
   * Pre-shape of a grasp whose request gives the facet's width: that width plus this on each
   * side (at least the largest perception error the grasp should tolerate), m, and never
   * less than min_grasp_opening_m nor more than the gripper opens. Deviation from paper
   * 001 (its hand opens fully): the 9 cm of tandem_arm's parallel gripper lands a finger on
   * a neighbour in a pile.
   */
  double grasp_margin_m = 0.02;
  double min_grasp_opening_m = 0.04;
  /**
   * The guarded move of a grasp stopped with the fingertips on something rather than
   * straddling the object when they are higher above the support than this fraction of
   * the facet's top height (and at least straddle_min_m): then the hand backs up and tries
   * again, at most regrasp_attempts times: with a sized opening the finger that touched (a
   * neighbour) goes inward by regrasp_step_m, the other stays; both touched: it opens
   * fully; fully open, one finger touched (the object itself, off by the perception
   * error): the hand moves regrasp_step_m toward that finger.
   */
  double straddle_fraction = 0.5;
  double straddle_min_m = 0.015;
  int regrasp_attempts = 2;
  double regrasp_step_m = 0.015;
  /** Closing: the hand goes at most this far below where the guarded move stopped, m. */
  double close_max_descent_m = 0.03;
  /** Longest time the fingers get to close or open, s (> 0). */
  double gripper_timeout_s = 3.0;
  /** Lift along n, m, and its speed, m/s; transport speed, m/s (> 0). */
  double lift_m = 0.12;
  double lift_speed_mps = 0.05;
  double transport_speed_mps = 0.15;
  /** Tool acceleration of straight moves, m/s^2 (> 0). */
  double accel_mps2 = 0.5;
  /** After opening over the bin, time for the object to fall and settle, s (>= 0). */
  double drop_wait_s = 1.5;
  /** Push / pull: opening between the fingers, m, so that they form one paddle. */
  double push_opening_m = 0.02;
  /** Push / pull: the fingers start this far behind the target along the motion, m (> 0). */
  double push_standoff_m = 0.06;
  /** Push / pull: height above the touched support the hand backs off to, m, and speed, m/s. */
  double push_backoff_m = 0.01;
  double push_speed_mps = 0.04;
  /** Retreat along n after a push, a failed grasp or a drop, m (> 0). */
  double retreat_m = 0.10;
  /** Push / pull succeed when an object moved at least this far, m. */
  double moved_success_m = 0.03;
  /** Gains of the tool pose servo, 1/s, and the damping of the least squares, (> 0). */
  double position_gain_per_s = 8.0;
  double rotation_gain_per_s = 8.0;
  double dls_damping = 0.01;
  /** Null-space motion of the joints toward mid-range, rad/s per (normalised) offset (>= 0). */
  double null_space_gain_per_s = 0.5;
};

/** One phase of a compliant action as it went. */
struct CompliantPhase {
  /** "launch", "guarded_move", "close", "lift", "transport", "drop", "push", "retreat", "home". */
  std::string name;
  PhaseStatus status = PhaseStatus::kSkipped;
  std::string reason;
  double sim_time_s = 0;
  /** Largest wrist force magnitude seen during the phase, N. */
  double peak_force_N = 0;
  /** A recovery move after the action failed (release, retreat, home), not part of the action. */
  bool recovery = false;
};

/** The outcome of a compliant action, judged by physics. */
struct CompliantOutcome {
  /**
   * kSuccess: grasp — an object left the table in the hand (and, with drop_W, landed in the
   * bin); push/pull — an object moved at least 3 cm. Else the first failure: kUnreachable
   * (no IK / no path to the launch pose), kNoContact (the guarded move reached its limit
   * without force), kGraspFailed (nothing in the hand after closing and lifting),
   * kNothingMoved, kCancelled, kInvalidRequest (the field in the reason).
   */
  CompliantStatus status = CompliantStatus::kInvalidRequest;
  std::string reason;
  std::string action;
  /** The scene object the action acted on (held, or moved most), empty if none. */
  std::string object;
  bool lifted = false;
  bool in_bin = false;
  /** How far `object` moved over the action (x, y, z), m. */
  double object_moved_m = 0;
  /**
   * Wrist force along the palm normal when the guarded move stopped, N, and the fingertips'
   * height then above the support plane, m.
   */
  double contact_force_N = 0;
  double contact_height_m = 0;
  /** Largest force with which the gripper pressed the table (or bin) during the action, N. */
  double peak_support_force_N = 0;
  std::vector<CompliantPhase> phases;
  double plan_s = 0;
  double sim_time_s = 0;
  double wall_s = 0;
  bool success() const { return status == CompliantStatus::kSuccess; }
};

}  // namespace tandem::task

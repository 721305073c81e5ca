#pragma once
/**
 * @file Where the holonomic base should stand to grasp an object, the base path there, and
 * the head angles that look at a point. Physics-free like pick_place.h: collisions reach it
 * through an injected StageValidityFn.
 *
 * The base is three joints of the model (tandem_mm: base_x_joint, base_y_joint prismatic,
 * base_theta_joint continuous about z) between the model root and base_link, so a base pose
 * is those joint values, in the model-root frame R (the root stands at X_WB in the world).
 * Everything that plans from a full position vector (PickPlacePlanner, SolveIk, the
 * collision checker) then sees the driven base without knowing it was driven.
 */

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "planning/ik.h"
#include "planning/joint_space.h"
#include "planning/kinematic_chain.h"
#include "planning/pick_place.h"
#include "planning/trajectory.h"
#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::planning {

/** A pose of the holonomic base: its joint values in the model-root frame R, m and rad. */
struct BasePose {
  double x_m = 0;
  double y_m = 0;
  double theta_rad = 0;
};

/** Parameters of a BasePlanner. Defaults suit tandem_mm at a table. */
struct BasePlacementParams {
  /** The base joints, in the order x (prismatic), y (prismatic), theta (revolute about z). */
  std::vector<std::string> base_joints = {"base_x_joint", "base_y_joint", "base_theta_joint"};
  /** The reach check's IK chain (as PickPlaceParams: base_link to the tool frame G). */
  std::string chain_base_link = "base_link";
  std::string tool_link = "gripper_tool_frame";
  /** The chain of straight tool motions, the torso still (PickPlaceParams::linear_chain_base_link).
   */
  std::string linear_chain_base_link = "torso_lift_link";

  /**
   * Candidate distances of the base origin outwards from a table edge, m (> 0). tandem_mm's
   * body reaches 0.3 m ahead of its origin and fits under the table top, its torso does
   * not: below about 0.1 m the torso meets the edge (the validity check rejects it).
   */
  std::vector<double> edge_distances_m = {0.15, 0.20, 0.25, 0.30, 0.35, 0.40};
  /** Candidate offsets along the edge from the object's foot point on it, m. */
  std::vector<double> lateral_offsets_m = {0.0, 0.1, -0.1, 0.2, -0.2, 0.3, -0.3};
  /** Candidate headings relative to facing the object, rad. */
  std::vector<double> yaw_offsets_rad = {0.0, 0.3, -0.3};
  /** An edge farther than this from the object gives no candidates, m (> 0). */
  double max_edge_distance_m = 0.7;
  /** Candidates scored by IK at most (the cheapest to reach first), >= 1. */
  int max_scored_candidates = 40;

  /** Grasps checked per candidate (the caller's list, best first), >= 1. */
  int max_grasps = 24;
  /** A candidate reaching this many of them is taken at once (>= 1). */
  int enough_grasps = 3;
  /**
   * Grasps farther than this from the IK chain's base link are out of reach without IK, m
   * (> 0): tandem_mm's shoulder, arm and hand span about 1 m.
   */
  double max_reach_m = 1.2;
  /**
   * The straight lines checked with each grasp, as the pick runs them (PickPlaceParams):
   * back along the approach to the pre-grasp, and up by lift_m, m (>= 0; 0 = skip), IK
   * waypoints every cartesian_step_m (> 0) with the torso still, no joint moving more than
   * max_cartesian_joint_step_rad (> 0) between two.
   */
  double approach_offset_m = 0.10;
  double lift_m = 0.12;
  double cartesian_step_m = 0.02;
  double max_cartesian_joint_step_rad = 0.35;
  /** Clearance of the grasp and pre-grasp IK solutions, m (>= 0). */
  double reach_padding_m = 0.002;
  /**
   * IK of the reach check: as PickPlaceParams::ik (20 seeds), so that a grasp the pick's IK
   * finds counts here too; with 6 seeds the check missed grasps the pick then reached.
   */
  IkParams ik = [] {
    IkParams p;
    p.timeout_s = 0.5;
    return p;
  }();
  /** Wall budget of FindPlacement, s (> 0). */
  double timeout_s = 20.0;

  /** Clearance the whole robot keeps while the base moves (and at the goal), m (>= 0). */
  double drive_padding_m = 0.02;
  /** Dense check step of base paths: translation, m (> 0), and rotation, rad (> 0). */
  double check_step_m = 0.01;
  double check_step_rad = 0.02;
  /** Travel cost: meters of driving that one radian of turning is worth (>= 0). */
  double turn_cost_m_per_rad = 0.3;
  /** Speed scale of the base trajectory, (0, 1] of the URDF velocity limits. */
  double speed_scale = 0.5;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/** Outcome of a base path query. */
enum class BasePathStatus {
  kClear,      ///< the whole path to the goal is collision free
  kBlocked,    ///< every path tried collides; `path` ends at the last free state of the first
  kCancelled,  ///< the cancel token fired
};
/** "clear", "blocked", "cancelled". */
const char* BasePathStatusName(BasePathStatus status);

/** A base path: waypoints (x, y, theta; theta unwrapped so it turns the short way). */
struct BasePath {
  BasePathStatus status = BasePathStatus::kBlocked;
  std::string reason;
  /** "straight" (x, y and theta together) or "rotate_drive_rotate"; empty when blocked. */
  std::string method;
  /** Waypoints in BasePlanner::space() order, from the start; when blocked, to the stop. */
  std::vector<std::vector<double>> path;
  /** The trajectory along `path` (what the executor runs, also when blocked). */
  Trajectory trajectory;
  /** Blocked: the first colliding state (full, model order); else empty. */
  std::vector<double> q_blocked;
  /** Blocked: fraction of the straight path that is free, 0..1; clear: 1. */
  double free_fraction = 0;
  int checks = 0;  ///< validity checks made
  bool ok() const { return status == BasePathStatus::kClear; }
};

/** Outcome of a base placement search. */
enum class BasePlacementStatus {
  kFound,        ///< `pose` reaches at least one grasp and the path there is clear
  kUnreachable,  ///< no candidate reaches a grasp by a clear path (or the time ran out)
  kCancelled,    ///< the cancel token fired
};
/** "found", "unreachable", "cancelled". */
const char* BasePlacementStatusName(BasePlacementStatus status);

/** Where the base should stand, and how it gets there. */
struct BasePlacement {
  BasePlacementStatus status = BasePlacementStatus::kUnreachable;
  std::string reason;
  BasePose pose;
  /** Grasps (of the first max_grasps) reachable from `pose` by IK, with their pre-grasps. */
  int grasps_reachable = 0;
  BasePath path;
  int candidates = 0;  ///< candidates generated
  int scored = 0;      ///< candidates whose grasps were checked by IK
  double time_s = 0;   ///< wall time of the search
  bool ok() const { return status == BasePlacementStatus::kFound; }
};

/**
 * Base placement and base paths for a robot whose model root stands at X_WB (a rotation
 * about z). Every query starts from a full position vector (model order); the arm, head and
 * fingers keep their values in it while the base moves, so the validity function sees the
 * whole robot as it will drive. The robot model must outlive the planner. Not thread-safe
 * when the validity function is not (one per job).
 */
class BasePlanner {
 public:
  /**
   * Throws std::invalid_argument for bad parameters, unknown joints or links, base joints of
   * the wrong types, or an IK chain that moves a base joint.
   */
  BasePlanner(const scene::RobotModel& robot, const Eigen::Isometry3d& X_WB,
              BasePlacementParams params = {});

  /** The base joints (x, y, theta) with their limits. */
  const JointSpace& space() const { return space_; }
  const BasePlacementParams& params() const { return params_; }

  /** The base pose in q_full (theta as stored, not wrapped). */
  BasePose Pose(const std::vector<double>& q_full) const;
  /** Writes a base pose into q_full. */
  void SetPose(const BasePose& pose, std::vector<double>& q_full) const;
  /** Cost of driving from a to b: distance plus turn_cost_m_per_rad times the shortest turn. */
  double TravelCost(const BasePose& a, const BasePose& b) const;

  /**
   * Candidate base poses around the table `table` facing the object at p_WO (world): on the
   * lines edge_distances_m outside each edge within max_edge_distance_m of the object, at
   * lateral_offsets_m from the object's foot point, heading at the object plus
   * yaw_offsets_rad; cheapest to reach from `from` first. No collision check.
   */
  std::vector<BasePose> Candidates(const scene::Table& table, const Eigen::Vector3d& p_WO,
                                   const BasePose& from) const;

  /**
   * How many of the first max_grasps grasps X_WG (world, best first) the arm reaches from
   * the base pose in q_full as the pick would: a collision-free IK solution at the grasp
   * (ContactMode::kTouchTarget), and from it the straight lines back to the pre-grasp and up
   * by lift_m (IK waypoints with the torso still, kTouchTarget, the pre-grasp kFree), all at
   * reach_padding_m. Stops counting at enough_grasps. q_full carries the finger pre-shape.
   */
  int CountReachable(const std::vector<double>& q_full,
                     const std::vector<Eigen::Isometry3d>& grasps_W, const StageValidityFn& valid,
                     const CancelToken& cancel = {}) const;

  /**
   * A base path from the base pose in q_start to `goal`, every state checked (kFree,
   * drive_padding_m) no further apart than check_step_m / check_step_rad: the straight
   * path first, then rotate-drive-rotate with the drive heading at the start's, the goal's,
   * and along the travel direction (forwards and backwards). When all collide the result is
   * kBlocked and its path runs the straight path up to its last free state (a bumper stop).
   */
  BasePath PlanPath(const std::vector<double>& q_start, const BasePose& goal,
                    const StageValidityFn& valid, const CancelToken& cancel = {}) const;

  /**
   * The base pose from which the object at p_WO can be grasped: candidates (cheapest to
   * reach first) that are collision free and have a clear path, scored by CountReachable;
   * the first that reaches enough_grasps wins, otherwise the one that reaches most (the
   * cheaper on a tie). The current pose is the first candidate, so a base that already
   * reaches the object stays. Not finding one, or running out of timeout_s, is kUnreachable
   * with the reason.
   */
  /**
   * `reach`, when given, replaces CountReachable as the score: the number of grasps reachable
   * from the full positions q (the candidate base pose set). PickRunner passes its own
   * grasp-approach planning, so that the placement agrees with what the pick will do.
   */
  using ReachFn = std::function<int(const std::vector<double>& q_full)>;
  BasePlacement FindPlacement(const std::vector<double>& q_start, const scene::Table& table,
                              const Eigen::Vector3d& p_WO,
                              const std::vector<Eigen::Isometry3d>& grasps_W,
                              const StageValidityFn& valid, const CancelToken& cancel = {},
                              const ReachFn& reach = {}) const;

 private:
  /** IK waypoints of a straight tool motion by d_W from q (solved at X_WG0), each valid. */
  bool StraightLineValid(std::vector<double> q, const Eigen::Isometry3d& X_WG0,
                         const Eigen::Vector3d& d_W, ContactMode mode,
                         const StageValidityFn& valid) const;
  /** Checks the polyline `poses` densely; fills `out` (status, path up to a collision). */
  bool CheckPolyline(const std::vector<double>& q_start, const std::vector<BasePose>& poses,
                     const StageValidityFn& valid, const CancelToken& cancel, BasePath& out) const;

  const scene::RobotModel* robot_;
  Eigen::Isometry3d X_WB_;
  double yaw_WB_ = 0;
  BasePlacementParams params_;
  JointSpace space_;
  KinematicChain chain_;
  KinematicChain linear_chain_;
};

/** The shortest equivalent angle, in [-pi, pi). */
double WrapAngle(double angle_rad);

/** Parameters of HeadAnglesToLookAt. */
struct HeadAimParams {
  std::string pan_joint = "head_pan_joint";    ///< revolute, turns the head about (about) z
  std::string tilt_joint = "head_tilt_joint";  ///< revolute, below the camera, after pan
  /** The viewing axis in the camera link's frame: +z of an optical frame (REP 103). */
  Eigen::Vector3d view_axis_C = Eigen::Vector3d::UnitZ();
  /** Angle between the viewing axis and the ray to the point that counts as aimed, rad (> 0). */
  double tolerance_rad = 1e-4;
  int max_iterations = 30;  ///< (>= 1)
};

/** What HeadAnglesToLookAt gives. */
enum class HeadAimStatus {
  kAimed,        ///< the viewing axis passes through the point (within tolerance_rad)
  kOutOfLimits,  ///< the point needs angles beyond the joint limits: pan and tilt clamped
  kUnreachable,  ///< no aim exists (the point on a joint axis or inside the head)
};
/** "aimed", "out_of_limits", "unreachable". */
const char* HeadAimStatusName(HeadAimStatus status);

/** Head angles that look at a point. */
struct HeadAim {
  HeadAimStatus status = HeadAimStatus::kUnreachable;
  std::string reason;
  double pan_rad = 0;   ///< head_pan_joint value (within its limits)
  double tilt_rad = 0;  ///< head_tilt_joint value (within its limits)
  /** Angle between the viewing axis at (pan, tilt) and the ray from the camera to p_W, rad. */
  double error_rad = 0;
  bool ok() const { return status == HeadAimStatus::kAimed; }
};

/**
 * Pan and tilt that point the viewing axis of `camera_link` at p_W (world), the rest of the
 * robot as in q_full (model order, root at X_WB). The camera sits off both axes, so the
 * angles are found by alternating one-axis aims (each turns its joint by the angle between
 * the viewing axis and the ray to the point, both projected onto the plane normal to the
 * joint's axis), which converges in a few iterations for points farther than the offsets. Angles
 * beyond the limits are clamped (kOutOfLimits). Throws std::invalid_argument for an unknown link or
 * joint, a joint that is not revolute, or a q_full of the wrong size. Thread-safe (pure).
 */
HeadAim HeadAnglesToLookAt(const scene::RobotModel& robot, const std::vector<double>& q_full,
                           const Eigen::Isometry3d& X_WB, const std::string& camera_link,
                           const Eigen::Vector3d& p_W, const HeadAimParams& params = {});

}  // namespace tandem::planning

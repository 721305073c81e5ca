#pragma once
/**
 * @file Pick and place run in physics: grasp selection, each stage planned from the physics
 * state (planning::PickPlacePlanner, validity = sim::CollisionChecker) and executed in
 * sim::SimWorld tick by tick; the outcome judged by physics (papers 000 and 003). The
 * holonomic base drives (planning::BasePlanner) and the head turns the same way: joint
 * motion of the kinematic robot, checked for collisions before it runs.
 */

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "grasp/grasp_types.h"
#include "planning/base_placement.h"
#include "planning/pick_place.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "sim/sim_world.h"
#include "task/compliant_action.h"
#include "task/motion_request.h"
#include "task/planning_world.h"
#include "task/statuses.h"

namespace tandem::task {
namespace internal {
class CompliantRun;
class MotionRun;
}  // namespace internal

/** What to pick and where to put it. */
struct PickRequest {
  /**
   * The id of the object to pick in the planning world (PlanningWorld::object_ids: a
   * perceived object of the world model, or an oracle's): the pick plans only on the
   * planning world (PickRunner::SetPlanningWorld) and takes the grasps of its model at its
   * pose there; physics judges the outcome. Required.
   */
  std::optional<int> perceived_object;
  /** Index into the object's grasps (PlanningWorld::grasps_O, best first); none = best first. */
  std::optional<int> grasp_index;
  /**
   * An explicit grasp X_WG (tool frame G in the world) with its pre-grasp opening, m;
   * overrides the object's candidates (tests, operator-posed grasps).
   */
  std::optional<Eigen::Isometry3d> X_WG;
  double opening_m = 0.09;
  /**
   * One attempt only, as paper 000's operator picks: after a failure the operator selects
   * again. Off: the next grasp is tried after a lift that failed (max_grasp_attempts).
   */
  bool single_attempt = false;
  /** Where the object's frame origin goes on the table (world x, y, m); none = where it stood. */
  std::optional<Eigen::Vector2d> place_xy_W;
  /**
   * When the arm reaches none of the grasps from where the base stands (IK of the first
   * BasePlacementParams::max_grasps, planning::BasePlanner::CountReachable), drive the base
   * to a pose that does (as Drive with reach_perceived) before the pick; reported in
   * PickOutcome::drive. Off: such a pick fails as "unreachable" without moving the base.
   */
  bool drive_if_needed = false;
  /**
   * Seed of the pick's planning (IK restarts, planner, path simplifier): the same request,
   * seed and physics state plan the same way whatever ran before (tests run several seeds).
   */
  uint64_t seed = 0;
};

/**
 * A drive of the holonomic base: exactly one of `base` (an explicit target) and
 * `reach_perceived` (stand where that planning-world object can be grasped).
 */
struct DriveRequest {
  /** Target base joint values (x, y, theta) in the model-root frame, m and rad. */
  std::optional<planning::BasePose> base;
  /**
   * A planning-world object's id (PickRequest::perceived_object): the base goes to
   * planning::BasePlanner::FindPlacement's pose for its grasps.
   */
  std::optional<int> reach_perceived;
};

/**
 * What the robot can ask its perception before a pick (PickRunner::SetLook): plain functions
 * that the workstation or an experiment provide over its camera and world model.
 */
struct LookHooks {
  /** The fraction (0..1) of the box (world, corners min_W and max_W) the world model has not seen.
   */
  std::function<double(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W)>
      unknown_fraction;
  /**
   * Takes a frame with the robot as it stands (joint positions q), integrates it into the
   * world model and returns the planning world of that (PlanningWorldFrom); nullopt when no
   * frame came.
   */
  std::function<std::optional<PlanningWorld>(const std::vector<double>& q)> look;
};

/** Parameters of a PickRunner. */
struct PickRunnerParams {
  planning::PickPlaceParams plan;
  sim::SimParams sim;
  grasp::GraspParams grasp;
  /**
   * The look before a pick (LookHooks): the region the arm moves in is the target's box
   * grown by look_margin_m sideways and look_above_m up; the head turns to it and a frame
   * is taken when more than look_unknown_fraction of it is unknown.
   */
  double look_margin_m = 0.15;
  double look_above_m = 0.25;
  double look_unknown_fraction = 0.5;
  /** Folder of the grasp cache (grasp::GraspCache); empty = generate every time. */
  std::string grasp_cache_dir;
  /** Control tick: the executor commands the arm and checks for cancel once per tick, s (> 0). */
  double tick_s = 1.0 / 60.0;
  /** Settling before the first stage and after the last, s (>= 0). */
  double settle_s = 2.0;
  /** Longest time the fingers get to close or open, s (> 0). */
  double gripper_timeout_s = 2.0;
  /** Still time after each arm motion, s (>= 0). */
  double hold_s = 0.2;
  /** Lifted: the object at least this far above the table and in both fingers, m. */
  double lift_success_m = 0.05;
  /**
   * After the lift, the fingers stopped at least this far from closed: the hand holds
   * something (the robot's own check, from the finger encoder; perceived picks), m.
   */
  double held_min_finger_m = 0.001;
  /** ... or the wrist F/T sensor reads at least this after the lift (a held thin edge), N. */
  double held_min_load_N = 0.3;
  /**
   * Grasps executed at most per pick when the request leaves the grasp open: after a lift
   * that fails (judged by physics) the hand lets go, goes home and tries the next candidate
   * from where the object now stands (>= 1).
   */
  int max_grasp_attempts = 3;
  /** Placed: the object's origin within this distance (x, y) of the target, m. */
  double place_tolerance_m = 0.03;
  /** Gripper links the target may touch (ContactMode::kTouchTarget) and the one it rides on. */
  std::vector<std::string> gripper_links = {"gripper_palm_link", "gripper_left_finger_link",
                                            "gripper_right_finger_link"};
  std::string carry_link = "gripper_palm_link";
  /** Base placement and base paths (Drive, PickRequest::drive_if_needed). */
  planning::BasePlacementParams base;
  /** Head joints and camera axis of PointHead; the camera link is the scene's camera_frame. */
  planning::HeadAimParams head;
  /** Speed scale of head motions, (0, 1] of the URDF velocity limits. */
  double head_speed_scale = 0.5;
  /** The compliant grasp, push and pull (RunCompliant). */
  CompliantParams compliant;
  /** The recovery motions (RunMotion). */
  MotionParams motion;
};

/**
 * `params` fitted to a robot: planning joints the robot lacks are dropped (tandem_arm has no
 * torso); when none is left (another arm: doro's Jaco) they are the chain's own joints from
 * chain_base_link to tool_link; a straight-motion chain base it lacks becomes the IK chain's
 * base.
 */
PickRunnerParams PickRunnerParamsFor(const scene::RobotModel& robot, PickRunnerParams params = {});

/** The joints with a position of their own on the path from link `base` down to `tool`, base
 * first; empty when `tool` does not hang below `base` or either is missing. */
std::vector<std::string> ChainJoints(const scene::RobotModel& robot, const std::string& base,
                                     const std::string& tool);

/** One stage as it went. */
struct StageOutcome {
  std::string name;
  /**
   * kPlaceFailed marks the release (the object stayed in the hand) or the lowering (it ended
   * off the target) of a pick whose place the judge failed.
   */
  StageStatus status = StageStatus::kSkipped;
  std::string reason;
  /** "cartesian", the planner's name, or "gripper". */
  std::string method;
  double plan_s = 0;     ///< IK + planning wall time
  double execute_s = 0;  ///< simulated time of the motion
  double wall_s = 0;     ///< wall time of the execution
  int waypoints = 0;
  /** Where the target object's frame origin was at the end of the stage (world, m). */
  Eigen::Vector3d object_p_W = Eigen::Vector3d::Zero();
};

/** A robot contact with the table or a non-target object (paper 003's minor collision). */
struct MinorCollision {
  std::string link, body, stage;
  double time_s = 0;  ///< simulated time of its first tick
};

/** The outcome of a drive of the base. */
struct DriveOutcome {
  /**
   * kDone (at the target), kUnreachable (no base pose reaches the object; the base did not
   * move), kBlocked (every path to the target collides: the base drove the straight path to
   * its last collision-free state and stopped there), kCancelled (stopped within one tick
   * where it was), kUnknownObject, kInvalidRequest (the field in the reason).
   */
  DriveStatus status = DriveStatus::kInvalidRequest;
  std::string reason;
  /** "straight" or "rotate_drive_rotate" (planning::BasePath), empty when nothing ran. */
  std::string method;
  /** The target, and where the base stands at the end (theta wrapped to [-pi, pi)). */
  planning::BasePose target;
  planning::BasePose base;
  /** reach_perceived: grasps reachable from the target (planning::BasePlacement). */
  int grasps_reachable = 0;
  /** Robot contacts with the table or objects while driving (none expected). */
  std::vector<MinorCollision> contacts;
  double plan_s = 0;      ///< wall time of the placement search and path check
  double sim_time_s = 0;  ///< simulated time of the motion
  double wall_s = 0;
  /** Distance driven from the start to `base`, m, and the turn, rad (>= 0). */
  double distance_m = 0;
  double turn_rad = 0;
  bool success() const { return status == DriveStatus::kDone; }
};

/** The outcome of PointHead. */
struct HeadOutcome {
  /**
   * kDone (the camera looks at the point), kOutOfLimits (turned as far as the limits
   * allow), kUnreachable (no aim exists; the head did not move), kCancelled,
   * kInvalidRequest (a point that is not finite, a robot without a head; in the reason).
   */
  HeadStatus status = HeadStatus::kInvalidRequest;
  std::string reason;
  double pan_rad = 0, tilt_rad = 0;  ///< the head joints at the end
  double error_rad = 0;  ///< angle between the viewing axis and the ray to the point at the aim
  double sim_time_s = 0;
  double wall_s = 0;
  bool success() const { return status == HeadStatus::kDone; }
};

/** The look before a pick (PickRunner::SetLook). */
struct LookOutcome {
  /** Unknown fraction of the region the arm moves in, before and after the look (-1: none). */
  double unknown_before = -1;
  double unknown_after = -1;
  /** The head turned and a new frame replaced the planning world. */
  bool looked = false;
  /** The head's motion to the region, when it turned. */
  HeadOutcome head;
};

/** The outcome of a pick, judged by physics. */
struct PickOutcome {
  /**
   * kSuccess (lifted, and placed when a place ran), or the first failure: kUnknownObject,
   * kNoGrasps, kUnreachable, kPlanningFailed, kGraspFailed, kPlaceFailed, kCancelled,
   * kInvalidRequest. Never kPlanned.
   */
  PickStatus status = PickStatus::kInvalidRequest;
  std::string reason;
  /** The model the robot believed it picked (PlanningWorld::models). */
  std::string model;
  /** The true object it went for, as the judge names it; empty when none was there. */
  std::string object;
  int grasp_index = -1;  ///< index of the grasp used, -1 for an explicit or no grasp
  std::string grasp_kind;
  int grasps_tried = 0;
  /** Executed grasps whose lift failed before the one reported, e.g. "grasp 9 (edge): lift: ...".
   */
  std::vector<std::string> failed_attempts;
  bool lifted = false;
  bool placed = false;
  bool started_upright = true;
  bool upright = true;
  double place_error_m = -1;  ///< distance (x, y) of the object from the target, m; -1 = none
  Eigen::Vector2d place_target_xy_W = Eigen::Vector2d::Zero();
  std::vector<MinorCollision> minor_collisions;
  /** Objects that toppled or fell off the table during the run (paper 003's major collision). */
  std::vector<std::string> major_collisions;
  std::vector<StageOutcome> stages;
  /** The drive before the pick (PickRequest::drive_if_needed), when one was needed. */
  std::optional<DriveOutcome> drive;
  /** The look before the pick, when the runner has LookHooks. */
  std::optional<LookOutcome> look;
  /**
   * A perceived pick that released the object: where the robot believes it put it (the hand's
   * pose at the release with the object where the hand closed on it).
   */
  std::optional<Eigen::Isometry3d> X_WO_released;
  /** The base drove (a drive ran and moved it). */
  bool drove = false;
  /** Base pose (joint values, model-root frame) at the end of the run. */
  planning::BasePose base;
  double select_s = 0;  ///< wall time of grasp generation and selection
  double sim_time_s = 0;
  double wall_s = 0;
  bool success() const { return status == PickStatus::kSuccess; }
};

/** Progress of a run, once per control tick. */
struct PickProgress {
  /** The pick stage; meaningful only while `label` is a stage name. */
  planning::PickStage stage = planning::PickStage::kPregrasp;
  double stage_fraction = 0;  ///< 0..1 within the stage (or the drive, or the head motion)
  double sim_time_s = 0;
  /**
   * What moves: PickStageName(stage) during a pick's stages, "drive" while the base drives
   * (Drive, or a pick's drive_if_needed), "head" while PointHead turns the head; a compliant
   * action's phase; a recovery motion's kind ("home", "gripper", "jog").
   */
  std::string label;
  /**
   * The action has failed and this motion only recovers from it (lets go, backs off, goes
   * home): the job stays "failed at" the stage where it failed (issue 9, item 4).
   */
  bool recovery = false;
};

/**
 * What a pick would do from the physics state now, planned and not run: the grasp Run would
 * take for the same request, and the tool's path through pre-grasp, approach and lift.
 */
struct PickPreview {
  /** kPlanned, or the status Run would end with (kUnknownObject, kUnreachable, ...). */
  PickStatus status = PickStatus::kInvalidRequest;
  std::string reason;
  /** The target's model (PlanningWorld::models). */
  std::string object;
  int grasp_index = -1;  ///< pass it as PickRequest::grasp_index to run this grasp
  std::string grasp_kind;
  int grasps_tried = 0;
  /** Tool frame origin along pre-grasp, approach and lift, world, about 2 cm apart, m. */
  std::vector<Eigen::Vector3d> tool_path_W;
  /** Full position vectors (model order) at the pre-grasp and at the grasp. */
  std::vector<double> q_pregrasp, q_grasp;
  /**
   * No grasp plans from where the base stands and the request may drive: Run drives the base
   * near the object first and plans the pick there (no tool path yet, grasp_index -1).
   */
  bool drive_first = false;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< the grasp's tool pose
  double plan_s = 0;                                       ///< wall time of selection and planning
  bool ok() const { return status == PickStatus::kPlanned; }
};

/**
 * Runs picks, base drives and head motions in a physics world built from a scene. The world
 * persists across calls (a second pick sees where the first left things and where the base
 * stands). Run, Drive and PointHead each check `cancel` once per control tick and call
 * `progress` once per tick: a job queue or an e-stop stops the robot within one tick (the
 * commanded positions freeze where it is) and the call returns "cancelled"; the next call
 * starts from there. Not thread-safe: one thread runs it, others cancel through the token.
 * The robot model must outlive the runner.
 */
class PickRunner {
 public:
  /** Throws std::invalid_argument for bad parameters, q_home of the wrong size, missing links. */
  PickRunner(const scene::Scene& scene, const scene::RobotModel& robot,
             const std::vector<double>& q_home, PickRunnerParams params = {});
  ~PickRunner();
  PickRunner(const PickRunner&) = delete;
  PickRunner& operator=(const PickRunner&) = delete;

  /**
   * Runs one pick and place. Unknown objects and grasp indices out of range are outcomes
   * ("unknown_object", "no_grasps") with the field in the reason, so callers can report them.
   */
  PickOutcome Run(const PickRequest& request, const CancelToken& cancel = {},
                  const std::function<void(const PickProgress&)>& progress = {});
  /**
   * Drives the base: to `request.base`, or to a pose from which `request.reach_perceived` can
   * be grasped (planning::BasePlanner::FindPlacement, the arm as it is). The path is checked
   * densely against the planning world (the whole robot,
   * BasePlacementParams::drive_padding_m) before it runs; a blocked path runs to its last
   * free state. Bad requests are outcomes ("invalid_request", "unknown_object").
   */
  DriveOutcome Drive(const DriveRequest& request, const CancelToken& cancel = {},
                     const std::function<void(const PickProgress&)>& progress = {});
  /**
   * Turns the head so that the camera (the scene's camera_frame) looks at p_W (world, m):
   * planning::HeadAnglesToLookAt from the robot as it stands, then a joint motion.
   */
  HeadOutcome PointHead(const Eigen::Vector3d& p_W, const CancelToken& cancel = {},
                        const std::function<void(const PickProgress&)>& progress = {});
  /**
   * Turns the head to the joint angles (pan, tilt), clamped to their limits (kOutOfLimits then,
   * the reason says so): paper 002's search tilt and neck angle.
   */
  HeadOutcome SetHead(double pan_rad, double tilt_rad, const CancelToken& cancel = {},
                      const std::function<void(const PickProgress&)>& progress = {});
  /**
   * Runs a compliant grasp, push or pull (paper 001, section 5) from the physics state: a
   * planned, collision-free motion to the launch pose above the target, then primitives
   * servoed tick by tick on the wrist force (CompliantParams), then home. Checks `cancel`
   * once per control tick (the arm freezes where it is, "cancelled"); `progress` gets the
   * phase name as label and the fraction of that phase. Bad fields are "invalid_request"
   * naming the field. The outcome is judged by physics (CompliantOutcome::status).
   */
  CompliantOutcome RunCompliant(const CompliantRequest& request, const CancelToken& cancel = {},
                                const std::function<void(const PickProgress&)>& progress = {});
  /**
   * Plans what RunCompliant(request) would do first from the physics state now, without
   * moving: the motion to the launch pose and the primitive's approach (the guarded move
   * down, a push's stroke) as the tool's path; `q_grasp` is the arm at the launch pose and
   * `grasp_kind` the action. The operator confirms it before it runs; planning is
   * deterministic, so RunCompliant from the same state takes the same path.
   */
  PickPreview PreviewCompliant(const CompliantRequest& request, const CancelToken& cancel = {});
  /**
   * Runs a recovery motion (issue 9, item 6): home the arm (planned from wherever it stands,
   * an object it rests on may be touched), open or close the gripper, or jog one joint of
   * JogJoints() slowly, its straight path checked for new collisions first (it stops before
   * one). Checks `cancel` once per control tick; `progress` gets the kind as label.
   */
  MotionOutcome RunMotion(const MotionRequest& request, const CancelToken& cancel = {},
                          const std::function<void(const PickProgress&)>& progress = {});
  /** The joints a jog may move: the planning joints (arm, and torso where there is one). */
  std::vector<std::string> JogJoints() const;
  /**
   * Puts object `index` at X_WO at rest and lets the world settle (settle_s at most):
   * experiments reset an object to the same pose before each trial.
   */
  void ResetObject(int index, const Eigen::Isometry3d& X_WO);

  /**
   * What picks and drives with a perceived object plan against from now on (issue 12): the
   * world model's support, fitted objects and occupied voxels (PlanningWorldFrom). Call it
   * again after each snapshot or fit; a pick updates the placed object's pose in it.
   */
  void SetPlanningWorld(PlanningWorld world);
  /**
   * How the robot looks again before it retries a pick whose lift failed (the failed grasp
   * may have moved the object): a function returning the planning world of a new look
   * (PlanningWorldFrom of a fresh snapshot; the oracle re-reads the truth), in which the
   * target keeps its id; nullopt or none set = retry on the planning world as it is.
   */
  void SetReperceive(std::function<std::optional<PlanningWorld>()> reperceive);
  /** The look before a pick (LookHooks, PickRunnerParams::look_*); empty hooks = no look. */
  void SetLook(LookHooks hooks);
  /** The planning world as the last pick left it (empty before SetPlanningWorld). */
  const PlanningWorld& planning_world() const;

  /** The robot's joint positions as its encoders read them (model order): what a frame of its
   * camera is taken with. */
  std::vector<double> joint_positions() const;

  /** Where the base stands: its joint values in the model-root frame. */
  planning::BasePose base_pose() const;

  /**
   * Plans what Run(request) would do from the physics state now (grasp selection, pre-grasp,
   * approach and lift) without moving anything: an operator confirms it before it runs.
   * Planning is deterministic, so Run from the same state takes the same grasp and path.
   */
  PickPreview Preview(const PickRequest& request, const CancelToken& cancel = {});
  /**
   * Lets the objects settle on the table (once; Run and Preview call it first). Call it
   * before the first snapshot so that what the sensor shows is what physics holds.
   */
  void Settle();

  /**
   * The simulator and the scene it was built from: the simulator's truth, for the judge,
   * the experiments' oracle (experiment/oracle_world.h) and tests; task code never plans on
   * them.
   */
  const sim::SimWorld& world() const;
  const scene::Scene& scene() const;
  const PickRunnerParams& params() const;
  /** The robot model it drives (its own kinematics: fair for task code). */
  const scene::RobotModel& robot() const;

 private:
  friend class internal::CompliantRun;  // RunCompliant's primitives (compliant_runner.cc)
  friend class internal::MotionRun;     // RunMotion's recovery motions (motion_runner.cc)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::task

#pragma once
/**
 * @file The stages of a pick and place (pre-grasp, approach, close, lift, carry, lower,
 * release, retreat, home), each solved by IK and planned in joint space. Physics-free: the
 * collision rules of each stage reach the caller through an injected validity function.
 */

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "planning/ik.h"
#include "planning/joint_space.h"
#include "planning/joint_space_planner.h"
#include "planning/kinematic_chain.h"
#include "planning/trajectory.h"

namespace tandem::planning {

/** The stages of a pick and place, in execution order. */
enum class PickStage {
  kPregrasp,  ///< free motion to the pre-grasp pose (approach offset back from the grasp)
  kApproach,  ///< straight tool motion along the approach onto the grasp
  kClose,     ///< fingers close with the force limit (no arm motion)
  kLift,      ///< straight up by lift_m
  kCarry,     ///< free motion with the object in hand to above the place pose
  kLower,     ///< straight down onto the place pose
  kRelease,   ///< fingers open (no arm motion)
  kRetreat,   ///< straight back along the approach, away from the object
  kHome,      ///< free motion to the home configuration
};
inline constexpr int kNumPickStages = 9;
/** Every stage in order. */
inline constexpr std::array<PickStage, kNumPickStages> kPickStages = {
    PickStage::kPregrasp, PickStage::kApproach, PickStage::kClose,
    PickStage::kLift,     PickStage::kCarry,    PickStage::kLower,
    PickStage::kRelease,  PickStage::kRetreat,  PickStage::kHome};
/** "pregrasp", "approach", "close", "lift", "carry", "lower", "release", "retreat", "home". */
const char* PickStageName(PickStage stage);

/**
 * Collision rules of a stage, which the caller maps to its checker: the app backs them with
 * sim::CollisionChecker (object allowed / attached).
 */
enum class ContactMode {
  kFree,         ///< every scene body is an obstacle (pre-grasp, home)
  kTouchTarget,  ///< the target object may touch the gripper links (approach, close, lift, retreat)
  kCarrying,     ///< the target rides in the hand and is checked with it (carry, lower)
};

/**
 * Validity of a full position vector (model order) under a stage's rules, keeping at least
 * `padding_m` from obstacles: true = collision free.
 */
using StageValidityFn =
    std::function<bool(const std::vector<double>& q_full, ContactMode mode, double padding_m)>;

/** Parameters of a PickPlacePlanner. Defaults suit tandem_mm and table-top objects. */
struct PickPlaceParams {
  /**
   * The joints that plan (JointSpace order): tandem_mm's torso and 7-DOF arm. The torso
   * matters: with it down the shoulder is 6 cm above the table top and grasps from above
   * (bowl rims, tops) are out of the wrist's reach.
   */
  std::vector<std::string> arm_joints = {
      "torso_lift_joint", "shoulder_pan_joint", "shoulder_lift_joint", "shoulder_roll_joint",
      "elbow_flex_joint", "forearm_roll_joint", "wrist_flex_joint",    "wrist_roll_joint"};
  /** The IK chain: from a link that does not move with arm_joints to the tool frame G. */
  std::string chain_base_link = "base_link";
  /**
   * Straight tool motions keep the joints above this link still (the slow torso): their IK
   * chain runs from here to the tool frame.
   */
  std::string linear_chain_base_link = "torso_lift_link";
  std::string tool_link = "gripper_tool_frame";
  /**
   * Continuous arm joints plan within +-this, rad (>= pi). The Jaco's six continuous joints
   * need a turn each side (task::PickRunnerParamsFor sets 2 pi): a pre-grasp at the end of a
   * straight line through +-pi must stay a valid goal. tandem_mm's wrist roll keeps pi.
   */
  double continuous_range_rad = 3.141592653589793;
  /** Pre-grasp: this far back from the grasp along -x of G, m (> 0). */
  double approach_offset_m = 0.10;
  /** Lift above the grasp, and carry height above the place pose, m (> 0). */
  double lift_m = 0.12;
  /** Retreat along -x of G after the release, m (> 0). */
  double retreat_m = 0.10;
  /** The object's bottom this far above the table when it is released, m (>= 0). */
  double place_clearance_m = 0.005;
  /** Spacing of the IK waypoints of straight tool motions, m (> 0). */
  double cartesian_step_m = 0.02;
  /** Largest change of any joint between two straight-motion waypoints, rad (> 0). */
  double max_cartesian_joint_step_rad = 0.35;
  /** Clearance kept in free motions (pre-grasp, carry, home), m (>= 0). */
  double transit_padding_m = 0.01;
  /** Clearance kept in straight motions near the table and objects, m (>= 0). */
  double linear_padding_m = 0.002;
  /** Speed scales of the time parameterisation, (0, 1]. */
  double transit_speed_scale = 0.6;
  double linear_speed_scale = 0.3;
  /** Dense re-check step of straight motions, rad (> 0). */
  double recheck_step_rad = 0.01;
  /**
   * IK of the stage targets. The budget is generous so the seeds, not the machine's load,
   * decide the answer: a pick plans the same way on a busy machine as on an idle one.
   */
  IkParams ik = [] {
    IkParams p;
    p.timeout_s = 0.5;
    return p;
  }();
  PlanParams plan;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/** What planning one stage gave. */
enum class StagePlanStatus {
  kPlanned,         ///< `trajectory` is ready to run
  kUnreachable,     ///< no collision-free IK solution of the stage's target pose
  kPlanningFailed,  ///< IK solved but no path (planner timeout, exhausted, invalid start)
  kCancelled,       ///< the cancel token fired
};
/** "planned", "unreachable", "planning_failed", "cancelled". */
const char* StagePlanStatusName(StagePlanStatus status);

/** A planned stage: status, the joint path (JointSpace order) and its trajectory. */
struct StagePlan {
  PickStage stage = PickStage::kPregrasp;
  StagePlanStatus status = StagePlanStatus::kPlanningFailed;
  std::string reason;
  /** "cartesian" (IK along the straight tool line) or the OMPL planner's name. */
  std::string method;
  std::vector<std::vector<double>> path;
  Trajectory trajectory;
  /** Full position vector (model order) at the end of the stage. */
  std::vector<double> q_end;
  /** Where a straight motion first collided (full, model order), for diagnostics; or empty. */
  std::vector<double> q_blocked;
  ContactMode mode = ContactMode::kFree;
  double ik_time_s = 0;
  double plan_time_s = 0;
  bool ok() const { return status == StagePlanStatus::kPlanned; }
};

/**
 * The two planned stages that bring an open hand onto a grasp, and the lift from it (as a
 * check that the grasp can be lifted; the executor re-plans it from the closed hand).
 */
struct GraspApproachPlan {
  StagePlan pregrasp;
  StagePlan approach;
  StagePlan lift;
  bool ok() const { return pregrasp.ok() && approach.ok() && lift.ok(); }
};

/** Pose of the tool frame G `offset_m` back from X_WG along its approach (-x of G). */
Eigen::Isometry3d PregraspPose(const Eigen::Isometry3d& X_WG, double offset_m);

/**
 * Where the tool must be to stand the carried object at (x, y) of `p_W_target` (its frame
 * origin; z = the table top) with the orientation it has in the hand, `clearance_m` above
 * the table: X_WG_place = X_WO_place * X_GO^-1, X_WO_place = [R_WO, (x, y, z + clearance)].
 */
Eigen::Isometry3d PlacePose(const Eigen::Vector3d& p_W_target, const Eigen::Isometry3d& X_WO_now,
                            const Eigen::Isometry3d& X_GO, double clearance_m);

/**
 * Plans the stages of a pick and place for a robot whose model root stands at X_WB. Each
 * stage starts from the full position vector the caller gives (the state the robot is
 * really in), so a caller that executes stage by stage plans each from the physics state.
 * Joints outside the arm (fingers, base, head) keep their values from the start state.
 * The robot model must outlive the planner. Not thread-safe (one per job).
 */
class PickPlacePlanner {
 public:
  /** Throws std::invalid_argument for unknown joints or links or bad parameters. */
  PickPlacePlanner(const scene::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                   PickPlaceParams params = {});

  const JointSpace& space() const { return space_; }
  const KinematicChain& chain() const { return chain_; }
  const PickPlaceParams& params() const { return params_; }
  /**
   * Seeds what the plans draw (IK restarts, the planner's and the simplifier's RNGs,
   * PlanParams::seed and IkParams::seed): the same query and seed plan the same way,
   * whatever was planned before.
   */
  void set_seed(uint64_t seed) {
    params_.plan.seed = seed;
    params_.ik.seed = seed;
  }
  /** Tool pose X_WG at full positions q. */
  Eigen::Isometry3d ToolPose(const std::vector<double>& q_full) const;

  /**
   * Pre-grasp and approach for a grasp X_WG: IK at the grasp (target may touch the gripper),
   * the straight approach solved backwards from it to the pre-grasp, the straight lift from
   * it, then a free path from q_start to the pre-grasp. `q_start` carries the pre-shaped
   * finger opening.
   */
  GraspApproachPlan PlanGraspApproach(const std::vector<double>& q_start,
                                      const Eigen::Isometry3d& X_WG, const StageValidityFn& valid,
                                      const CancelToken& cancel = {});
  /** A straight tool motion by d_W (world, m) from q_start under `mode`. */
  StagePlan PlanLinear(PickStage stage, const std::vector<double>& q_start,
                       const Eigen::Vector3d& d_W, ContactMode mode, const StageValidityFn& valid,
                       const CancelToken& cancel = {});
  /** A free motion to tool pose X_WG (IK, then the planner) under `mode`. */
  StagePlan PlanToPose(PickStage stage, const std::vector<double>& q_start,
                       const Eigen::Isometry3d& X_WG, ContactMode mode,
                       const StageValidityFn& valid, const CancelToken& cancel = {});
  /** A free motion to the arm joints of q_goal (full) under `mode`. */
  StagePlan PlanToJoints(PickStage stage, const std::vector<double>& q_start,
                         const std::vector<double>& q_goal, ContactMode mode,
                         const StageValidityFn& valid, const CancelToken& cancel = {});

 private:
  /** Collision-free IK of X_WG under mode/padding, seeded from q_seed then at random. */
  IkResult Solve(const Eigen::Isometry3d& X_WG, const std::vector<double>& q_seed, ContactMode mode,
                 double padding_m, const StageValidityFn& valid, uint64_t seed,
                 const CancelToken& cancel) const;
  /** IK waypoints along a straight tool line; empty path (and a reason) when it breaks. */
  std::vector<std::vector<double>> CartesianPath(const std::vector<double>& q_start,
                                                 const Eigen::Vector3d& d_W, ContactMode mode,
                                                 const StageValidityFn& valid, std::string& reason,
                                                 std::vector<double>* q_blocked) const;
  void Finish(StagePlan& plan, const std::vector<double>& q_start, double speed_scale) const;

  const scene::RobotModel* robot_;
  Eigen::Isometry3d X_WB_;
  PickPlaceParams params_;
  JointSpace space_;
  KinematicChain chain_;
  KinematicChain linear_chain_;
  int tool_link_ = -1;
};

}  // namespace tandem::planning

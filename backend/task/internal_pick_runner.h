#pragma once
/**
 * @file The state of a PickRunner (its pimpl), shared by pick_runner.cc (construction,
 * preview, the pick's attempts), pick_execution.cc (ticks, trajectories, the gripper),
 * pick_stages.cc (grasp choice, lift, carry, place, the judge), base_motion.cc (drives, head
 * motions), compliant_runner.cc (paper 001's compliant grasp, push and pull) and
 * motion_runner.cc (recovery motions). Private to tandem_task.
 */

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/stopwatch.h"
#include "scene/robot_interface.h"
#include "sim/collision_checker.h"
#include "sim/outcome_judge.h"
#include "task/pick_runner.h"
#include "task/planning_world.h"

namespace tandem::task {
namespace internal {

using Clock = std::chrono::steady_clock;

/** A stage plan's status as a stage outcome's (kDone when planned). */
inline StageStatus StageStatusOf(planning::StagePlanStatus s) {
  switch (s) {
    case planning::StagePlanStatus::kPlanned:
      return StageStatus::kDone;
    case planning::StagePlanStatus::kUnreachable:
      return StageStatus::kUnreachable;
    case planning::StagePlanStatus::kPlanningFailed:
      return StageStatus::kPlanningFailed;
    case planning::StagePlanStatus::kCancelled:
      return StageStatus::kCancelled;
  }
  return StageStatus::kPlanningFailed;
}

/** The pick's end when a stage plan failed with `s` (kPlanned for a plan that did not). */
inline PickStatus PickStatusOf(planning::StagePlanStatus s) {
  switch (s) {
    case planning::StagePlanStatus::kPlanned:
      return PickStatus::kPlanned;
    case planning::StagePlanStatus::kUnreachable:
      return PickStatus::kUnreachable;
    case planning::StagePlanStatus::kPlanningFailed:
      return PickStatus::kPlanningFailed;
    case planning::StagePlanStatus::kCancelled:
      return PickStatus::kCancelled;
  }
  return PickStatus::kPlanningFailed;
}

/** A base pose with theta wrapped to [-pi, pi). */
inline planning::BasePose Wrapped(planning::BasePose b) {
  b.theta_rad = planning::WrapAngle(b.theta_rad);
  return b;
}

/** A number for a message: three significant digits ("0.25", "1.2e+03"). */
inline std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/** One grasp to try: the tool pose in the world and the opening to pre-shape to. */
struct Candidate {
  Eigen::Isometry3d X_WG;
  double opening_m = 0;
  int index = -1;
  std::string kind;
};

}  // namespace internal

struct PickRunner::Impl {
  PickRunner* owner = nullptr;
  /**
   * The scene the simulator was built from: the simulator's and its judge's, never a
   * decision's (task code plans on `planning` and senses through `io`).
   */
  scene::Scene sim_scene;
  /** Where the robot stands in the world and its camera link (the robot's own knowledge). */
  scene::RobotPlacement placement;
  const scene::RobotModel* robot = nullptr;
  std::vector<double> q_home;
  PickRunnerParams p;
  /** The simulated robot; task code reaches it only through `io` (commands, sensors). */
  std::unique_ptr<sim::SimWorld> world;
  scene::RobotInterface* io = nullptr;
  /** Physics' verdicts for the outcomes (sim/outcome_judge.h); never a decision's input. */
  std::unique_ptr<sim::OutcomeJudge> judge;
  /** What every motion is planned against (SetPlanningWorld; empty at first) and its checker. */
  PlanningWorld planning;
  std::unique_ptr<sim::CollisionChecker> planning_checker;
  mutable std::vector<std::optional<std::vector<grasp::GraspCandidate>>> planning_grasps;
  /** PickRunner::SetLook's functions; empty = none. */
  LookHooks look;
  /** PickRunner::SetReperceive's function; empty = none. */
  std::function<std::optional<PlanningWorld>()> reperceive;
  /** Grasps generated for a model whose planning world gave none, by model name. */
  mutable std::map<std::string, std::vector<grasp::GraspCandidate>> model_grasps;
  /** The checker motions are checked with (planning_checker). */
  sim::CollisionChecker* checker = nullptr;
  /** The run's target in `planning` (scene.objects index), -1 for none. */
  int plan_target = -1;
  /** The target in the tool frame as the hand closed on it (where the robot believes it is). */
  Eigen::Isometry3d X_GO_held = Eigen::Isometry3d::Identity();
  std::unique_ptr<planning::PickPlacePlanner> planner;
  /** Null when the robot has no base joints (PickRunnerParams::base.base_joints). */
  std::unique_ptr<planning::BasePlanner> base;
  /** Pan and tilt; empty when the robot lacks them or the scene's camera link. */
  planning::JointSpace head_space;
  int finger_q = -1;
  double finger_upper = 0;
  int carry_link = -1;
  bool settled = false;

  // State of the run in progress.
  /** Which true object the target is (the judge's, to score the outcome), or -1. */
  int target = -1;
  planning::ContactMode mode = planning::ContactMode::kFree;
  bool attached = false;
  std::set<std::pair<std::string, std::string>> baseline_contacts, touching;
  PickOutcome* out = nullptr;
  planning::PickStage stage = planning::PickStage::kPregrasp;
  CancelToken cancel;
  std::function<void(const PickProgress&)> progress;
  /** "drive" or "head" while those move (PickProgress::label); empty during pick stages. */
  std::string activity;
  /** The action failed; what moves now only recovers from it (PickProgress::recovery). */
  bool recovering = false;
  /** Where robot contacts with the scene are recorded (the pick's minor collisions, or a drive's).
   */
  std::vector<MinorCollision>* contacts = nullptr;

  /** The start of a compliant action, a preview or a recovery motion: nothing carried over. */
  void BeginAction(const CancelToken& c, std::function<void(const PickProgress&)> report) {
    out = nullptr;
    contacts = nullptr;
    UseTarget(std::nullopt);
    cancel = c;
    progress = std::move(report);
    target = -1;
    recovering = false;
    planner->set_seed(0);  // a compliant action or a motion plans the same way each time
  }

  /** The scene motions are planned in, and the target's index in it. */
  const scene::Scene& PlanScene() const { return planning.scene; }
  int PlanTarget() const { return plan_target; }
  /** Targets the planning world's object `perceived_id` (the judge names it), or none. */
  void UseTarget(std::optional<int> perceived_id);
  /** Sets the target of a pick request; false with status and reason. */
  bool Target(const PickRequest& r, PickStatus& status, std::string& reason);
  /**
   * A compliant action's target stands at p_s on the support (normal n), up to top_m above
   * it, within radius_m: the planning world forgets its occupied voxels, since the hand may
   * touch what it acts on (a pick allows the same for its target), and it leaves with a
   * grasp. The next job plans on a fresh world model.
   */
  void ForgetTarget(const Eigen::Vector3d& p_s, const Eigen::Vector3d& n, double top_m,
                    double radius_m);
  /** Where the robot believes the target is now: in the hand (X_GO_held) when attached. */
  Eigen::Isometry3d BelievedTargetPose() const;
  StageOutcome& Stage(planning::PickStage s) { return out->stages[static_cast<int>(s)]; }
  std::string Label() const { return activity.empty() ? PickStageName(stage) : activity; }
  /** Runs a trajectory of `space`'s joints tick by tick, then holds hold_s; false if cancelled. */
  bool Follow(const planning::JointSpace& space, const planning::Trajectory& trajectory);
  /** Drive() without the per-call set-up: from Run (drive_if_needed) and Drive. */
  DriveOutcome DriveTo(const DriveRequest& r);
  /** DriveTo's plan to where the target can be grasped (BasePlanner::FindPlacement), or
   * nullopt with d's status and reason set when no placement is found. */
  std::optional<planning::BasePath> PlanReachDrive(DriveOutcome& d);
  /** How many of the first 48 candidates (up to p.base.enough_grasps) plan a grasp approach
   * from q_at: FindPlacement's score of a base pose. */
  int ReachableGrasps(const std::vector<internal::Candidate>& cands,
                      const std::vector<double>& q_at);
  /** Drives `path` (when planned) and sets d's sim time, status and reason. */
  void FollowDrive(const planning::BasePath& path, DriveOutcome& d);
  /** The drive of a pick that needs one; false (and the pick's status) when it fails. */
  bool DriveForPick(PickOutcome& o);
  void ApplyMode(planning::ContactMode m,
                 const Eigen::Isometry3d& X_PO = Eigen::Isometry3d::Identity());
  planning::StageValidityFn Validity();
  bool Tick(const std::vector<double>& q_cmd);
  void RecordContacts();
  bool Execute(const planning::StagePlan& plan);
  bool MoveGripper(double finger_m);
  bool PlanFailed(const planning::StagePlan& plan);
  std::vector<internal::Candidate> Candidates(const PickRequest& r, std::string& error) const;
  bool SelectAndApproach(const PickRequest& r, int min_index, planning::GraspApproachPlan& plan,
                         internal::Candidate& used);
  bool LiftAndCheck();
  bool CarryAndPlace(const Eigen::Vector3d& p_W_target);
  bool ReleaseRetreatHome(double open_finger_m);
  void Judge(const Eigen::Vector3d& p_W_target, bool placing, const std::vector<bool>& toppled0,
             const std::vector<bool>& fell0);
  /** Turns the head so that the camera looks at p_W (PointHead's motion); fills h but times. */
  void TurnHead(const Eigen::Vector3d& p_W, HeadOutcome& h);
  /** The head's joint motion to (pan, tilt); kDone when `exact`, else kOutOfLimits. */
  void MoveHeadTo(double pan_rad, double tilt_rad, bool exact, HeadOutcome& h);
  /** The frame of PointHead and SetHead around `move` (validity, settle, contacts, timing). */
  HeadOutcome HeadMotion(const CancelToken& cancel_token,
                         const std::function<void(const PickProgress&)>& on_progress,
                         const std::function<void(Impl&, HeadOutcome&)>& move);
  /**
   * Before a pick's first motion (issue 12): when the world model has not seen most of the
   * region the arm moves in (PickRunnerParams::look_*), the head turns to it and the robot
   * takes a frame (LookHooks), then plans on the new world. o.look says what it did; false
   * when cancelled.
   */
  bool LookFirst(PickOutcome& o);
  /** Before a retry: the planning world of a new look (`reperceive`), the target re-found. */
  void Reperceive(int id);
  /** Resets every stage outcome to "skipped" (before the drive, or a retry with another grasp). */
  void ResetStages() const;
  /**
   * The attempts of a pick (pick_runner.cc): a grasp planned and executed, a drive first when
   * none plans from here, the next candidate after a lift that failed. True when the object
   * was lifted and its place ran.
   */
  bool Attempts(const PickRequest& request, const Eigen::Vector3d& p_W_target);
  /** One executed grasp: pre-grasp, approach, close, lift; then carry, place and release. */
  bool ExecuteGrasp(const internal::Candidate& used, const planning::GraspApproachPlan& approach,
                    const Eigen::Vector3d& p_W_target, bool& lifted);
  std::vector<double> Now() const { return io->joint_positions(); }
  /**
   * The robot's own "something is in the hand", for a pick's lift and a compliant grasp's
   * lift and transport: the fingers stopped short of closing (the finger encoder), or the
   * wrist carries a load (the F/T sensor: a thin edge held between closed fingers).
   */
  bool Holding() const {
    return Now()[finger_q] > p.held_min_finger_m ||
           io->WristWrench().force_N.norm() > p.held_min_load_N;
  }
  /**
   * A state the planner takes no start in (folded onto itself, touching an object): the
   * joints go straight toward `home`, a little each tick, until `valid` accepts the state (at
   * most 2 s). Returns what it did ("" when the state was valid). motion_runner.cc.
   */
  std::string TowardHome(const planning::StageValidityFn& valid, planning::ContactMode contact,
                         const std::vector<double>& home);
  /** The robot's collisions at q (padding: the planner's linear padding), as (a, b) names. */
  std::set<std::pair<std::string, std::string>> CollidingPairs(const std::vector<double>& q) const;
  /**
   * The place target for the frame origin such that the object's lowest point, as it hangs
   * in the hand now (a pinched rim lets it swing), touches the table at p_W_target.z.
   */
  Eigen::Vector3d Lowest(const Eigen::Vector3d& p_W_target, const Eigen::Isometry3d& X_WO) const {
    double min_z = 0;
    for (const auto& p_O : PlanScene().objects[PlanTarget()].mesh->positions) {
      min_z = std::min(min_z, (X_WO.linear() * p_O.cast<double>()).z());
    }
    return p_W_target - Eigen::Vector3d(0, 0, min_z);
  }
};

}  // namespace tandem::task

#pragma once
/**
 * @file Pick and place run in physics: grasp selection, each stage planned from the physics
 * state (planning::PickPlacePlanner, validity = sim::CollisionChecker) and executed in
 * sim::SimWorld tick by tick; the outcome judged by physics (papers 000 and 003).
 */

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "grasp/grasp_types.h"
#include "planning/pick_place.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "sim/sim_world.h"

namespace tandem::app {

/** What to pick and where to put it. */
struct PickRequest {
  /** Scene object name. */
  std::string object;
  /** Index into PickRunner::Grasps(object) (best first); none = try them best first. */
  std::optional<int> grasp_index;
  /**
   * An explicit grasp X_WG (tool frame G in the world) with its pre-grasp opening, m;
   * overrides the object's candidates (tests, operator-posed grasps).
   */
  std::optional<Eigen::Isometry3d> X_WG;
  double opening_m = 0.09;
  /** Where the object's frame origin goes on the table (world x, y, m); none = where it stood. */
  std::optional<Eigen::Vector2d> place_xy_W;
};

/** Parameters of a PickRunner. */
struct PickRunnerParams {
  planning::PickPlaceParams plan;
  sim::SimParams sim;
  grasp::GraspParams grasp;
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
};

/** One stage as it went. */
struct StageOutcome {
  std::string name;
  /** "done", "unreachable", "planning_failed", "grasp_failed", "cancelled", "skipped". */
  std::string status = "skipped";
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

/** The outcome of a pick, judged by physics. */
struct PickOutcome {
  /**
   * "success" (lifted, and placed when a place ran), or the first failure: "unknown_object",
   * "no_grasps", "unreachable", "planning_failed", "grasp_failed", "place_failed",
   * "cancelled".
   */
  std::string status;
  std::string reason;
  std::string object;
  int grasp_index = -1;  ///< index of the grasp used, -1 for an explicit or no grasp
  std::string grasp_kind;
  int grasps_tried = 0;
  /** Executed grasps whose lift failed before the one reported, e.g. "grasp 9 (edge): lift: ...". */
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
  double select_s = 0;  ///< wall time of grasp generation and selection
  double sim_time_s = 0;
  double wall_s = 0;
  bool success() const { return status == "success"; }
};

/** Progress of a run, once per control tick. */
struct PickProgress {
  planning::PickStage stage;
  double stage_fraction = 0;  ///< 0..1 within the stage
  double sim_time_s = 0;
};

/** The outcome as JSON (snake_case with unit suffixes). */
std::string PickOutcomeToJson(const PickOutcome& outcome);

/**
 * Runs picks in a physics world built from a scene. The world persists across Run calls
 * (a second pick sees where the first left things). Run checks `cancel` once per control
 * tick: a job queue or an e-stop stops the arm within one tick (the commanded positions
 * freeze where the arm is) and Run returns "cancelled". Not thread-safe: one thread runs it,
 * others cancel through the token. The robot model must outlive the runner.
 */
class PickRunner {
 public:
  /** Throws std::invalid_argument for bad parameters, q_home of the wrong size, missing links. */
  PickRunner(const scene::Scene& scene, const scene::RobotModel& robot,
             const std::vector<double>& q_home, PickRunnerParams params = {});
  ~PickRunner();
  PickRunner(const PickRunner&) = delete;
  PickRunner& operator=(const PickRunner&) = delete;

  /** Scene index of an object, or -1. */
  int FindObject(const std::string& name) const;
  /** The grasps of object `index` (its mesh), best first: what PickRequest::grasp_index counts. */
  std::vector<grasp::GraspCandidate> Grasps(int index) const;
  /**
   * Runs one pick and place. Unknown objects and grasp indices out of range are outcomes
   * ("unknown_object", "no_grasps") with the field in the reason, so callers can report them.
   */
  PickOutcome Run(const PickRequest& request, const CancelToken& cancel = {},
                  const std::function<void(const PickProgress&)>& progress = {});

  const sim::SimWorld& world() const;
  const scene::Scene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::app

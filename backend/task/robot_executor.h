#pragma once
/**
 * @file The robot executor (issue 4, item 6): one robot job at a time from a queue, on its own
 * thread, over a PickRunner whose physics world is the robot's world. Jobs report stage and
 * progress, can wait for the operator to confirm their plan, can be cancelled; an e-stop stops
 * all motion within one control tick and refuses jobs until it is released. Callers never
 * block on a job: every method returns at once.
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/service_error.h"
#include "task/compliant_action.h"
#include "task/fetch_back.h"
#include "task/pick_runner.h"

namespace tandem::task {

/** Where a job is. Terminal: kDone, kFailed, kCancelled. */
enum class JobState {
  kQueued,                ///< waiting for the robot
  kPlanning,              ///< planning its preview (jobs that wait for confirmation)
  kAwaitingConfirmation,  ///< planned; holds the robot until confirmed or cancelled
  kRunning,
  kDone,       ///< ran to the end and the pick succeeded
  kFailed,     ///< ran (or planned) and failed: the outcome says why
  kCancelled,  ///< cancelled by the operator or by the e-stop
};
/** "queued", "planning", "awaiting_confirmation", "running", "done", "failed", "cancelled". */
const char* JobStateName(JobState state);
bool IsTerminal(JobState state);

/** What a job does: a pick (issue 4), a compliant action, or a recovery motion. */
struct JobRequest {
  PickRequest pick;
  /**
   * What the job plans on: the world model as it stood when the job was asked for
   * (PickRunner::SetPlanningWorld before it runs). Required for a pick (pick.perceived_object
   * is one of its objects); a compliant action or a motion without one plans on what the
   * runner planned on last.
   */
  std::shared_ptr<const PlanningWorld> planning;
  /** The model a pick believes it picks (PlanningWorld::models), for the record and the page. */
  std::string model;
  /**
   * A compliant grasp, push or pull (paper 001) instead of the pick; `pick` is then unused.
   * With confirm_first it plans its launch and approach (PickRunner::PreviewCompliant) and
   * waits for Confirm, like a pick.
   */
  std::optional<CompliantRequest> compliant;
  /** A recovery motion (home, gripper, jog; issue 9) instead of the pick; never waits. */
  std::optional<MotionRequest> motion;
  /**
   * Paper 002's fetch from the back row (FetchBack) instead of the pick: its stages are the
   * job's; frames come from RobotExecutor::SetFrames. Never waits for confirmation.
   */
  std::optional<FetchRequest> fetch;
  /** The facet a compliant job acts on ("" and 0 for an operator's pixel or a pick). */
  std::string facets_id;
  int facet = 0;
  /** Plan first and wait for Confirm (the page's preview); false = run when its turn comes. */
  bool confirm_first = false;
  /** Who asked (the page's selection id, "cli", ...), recorded with the job. */
  std::string origin;
};

/** "pick", "compliant", "motion" or "fetch". */
const char* JobKindName(const JobRequest& request);

/** A job as the operator sees it: a copy, safe to keep. */
struct JobInfo {
  std::string id;  ///< "job-0001", ...
  JobRequest request;
  JobState state = JobState::kQueued;
  /**
   * Grows with every change of the job (state, stage, progress): of two copies the one with
   * the larger seq is newer, whatever order they arrive in.
   */
  int64_t seq = 0;
  /** The job's stages in order (pick stages, compliant phases, or the motion's one). */
  std::vector<std::string> stages;
  /**
   * The stage now; once the job ended, where it ended: a failed job's stage is the one that
   * failed (also in failed_stage), a cancelled job's the one it was cancelled in.
   */
  std::string stage;
  double progress = 0;  ///< 0..1 over the whole job; recovery moves do not advance it
  /** Where the job failed; set from the first recovery move on (and at the end). */
  std::string failed_stage;
  /** The recovery move running now (release, retreat, home after a failure), "" when none. */
  std::string recovery_stage;
  /** The recovery moves that ran to the end after the failure, in order. */
  std::vector<std::string> recovered;
  double sim_time_s = 0;               ///< simulated time since the job started running
  std::optional<PickPreview> preview;  ///< after planning (confirm_first jobs)
  std::optional<PickOutcome> outcome;  ///< when it ran (terminal)
  std::optional<CompliantOutcome> compliant_outcome;  ///< a compliant job, when it ran
  std::optional<MotionOutcome> motion_outcome;        ///< a motion job, when it ran
  std::optional<FetchOutcome> fetch_outcome;          ///< a fetch job, when it ran
  std::string message;  ///< why it was cancelled or failed, for the operator
  int64_t created_unix_ms = 0, started_unix_ms = 0, finished_unix_ms = 0;
};

/** The simulated robot's state the executor publishes while the robot moves. */
struct WorldState {
  std::vector<double> q;  ///< the joint encoders, model order
  /**
   * Where the simulated camera renders the scene objects (scene order; sim/sensor_scene.h):
   * the sensor simulation's input, for the renderer, never a decision's.
   */
  std::vector<Eigen::Isometry3d> X_WO;
  double sim_time_s = 0;
};

struct RobotExecutorParams {
  PickRunnerParams runner;
  /** Jobs waiting at most (running one not counted); more are refused ("queue_full"). */
  int max_queued = 16;
  /**
   * Simulated seconds per wall second: 1 paces motion like the real robot (live camera at
   * real speed), 0 = as fast as the physics runs (tests, batch runs).
   */
  double sim_speed = 1.0;
  /** Most world states published per wall second while moving (> 0). */
  double world_rate_hz = 30.0;
  /** Terminal jobs kept for List/Find (oldest dropped first). */
  int keep_finished = 200;
};

/**
 * Runs robot jobs one at a time. `on_job` is called (on the executor thread) whenever a job
 * changes (state, stage, progress at most ~10 times a second); `on_world` with the physics
 * state while the robot moves and after each job. Both must be cheap and thread-safe
 * relative to the caller's other threads. All public methods are thread-safe.
 */
class RobotExecutor {
 public:
  using JobCallback = std::function<void(const JobInfo&)>;
  using WorldCallback = std::function<void(const WorldState&)>;

  /** Builds the physics world and starts the executor thread. Throws on bad parameters. */
  RobotExecutor(const scene::Scene& scene, const scene::RobotModel& robot,
                const std::vector<double>& q_home, RobotExecutorParams params = {},
                JobCallback on_job = {}, WorldCallback on_world = {});
  /** Cancels what runs and waits for the thread. */
  ~RobotExecutor();
  RobotExecutor(const RobotExecutor&) = delete;
  RobotExecutor& operator=(const RobotExecutor&) = delete;

  /**
   * Queues a job and returns it (state queued). Throws ServiceError kConflict "estop_engaged"
   * while the e-stop is engaged, kBusy "queue_full" past max_queued, kBadInput (field
   * "object") for an object the scene does not have.
   */
  JobInfo Submit(const JobRequest& request);
  /**
   * Lets an awaiting_confirmation job run (it is running when this returns). Throws
   * ServiceError kNotFound (field "id") / kConflict "bad_state".
   */
  JobInfo Confirm(const std::string& id);
  /**
   * Cancels a job: a queued or awaiting one ends at once, a running one stops within one
   * control tick (the arm holds where it is). Terminal jobs: ServiceError kConflict "bad_state".
   */
  JobInfo Cancel(const std::string& id);
  /**
   * Engages the e-stop: the running job stops within one control tick, every queued or
   * awaiting job is cancelled, and Submit refuses until Release.
   */
  void EngageEStop(const std::string& reason = "e-stop");
  void ReleaseEStop();
  bool estop_engaged() const;

  std::optional<JobInfo> Find(const std::string& id) const;
  /** Every job known, oldest first (terminal ones up to keep_finished). */
  std::vector<JobInfo> List() const;
  /** The physics state now (a copy, taken between ticks). */
  WorldState World() const;
  /**
   * The look before a pick (PickRunner::SetLook), from the next job on. The hooks run on the
   * executor's thread; the world state is published before each look's frame.
   */
  void SetLook(LookHooks hooks);
  /**
   * The head camera's frames for fetch jobs (FetchBack's FrameSource), from the next job on.
   * The source runs on the executor's thread; the world state is published before each frame.
   * A fetch job without one fails ("no camera").
   */
  void SetFrames(FrameSource frames, FetchParams params = {});
  /** The joints a jog job may move (PickRunner::JogJoints). */
  std::vector<std::string> JogJoints() const;
  /**
   * Commands that reached the simulated robot so far (sim::SimWorld::command_count): a test
   * reads it around an e-stop. Any thread.
   */
  uint64_t robot_commands() const;
  /** Blocks until no job is queued, planning or running (tests, CLI); false on timeout. */
  bool WaitIdle(double timeout_s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::task

#pragma once
/**
 * @file The clearing task of paper 001 (section 7, Fig. 9): snapshot -> facets -> one
 * compliant action, again and again, until no facet remains on the table; grasped objects
 * are dropped into the scene's bin. Each action's outcome and time are recorded.
 */

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/facet_service.h"
#include "app/task_names.h"
#include "app/workstation.h"

namespace tandem::app {

struct ClearingParams {
  /** Actions at most before the run stops (1..200). */
  int max_actions = 20;
  /** Noisy snapshots (the sensor model) or clean ones. */
  bool noise = true;
  /** The run stops after this many failed actions in a row (>= 1). */
  int max_failures_in_row = 4;
  /** A facet whose COG is within this of an earlier failed grasp's target is pushed instead, m. */
  double retry_radius_m = 0.03;
  /** Longest wait for one action's job, s (> 0). */
  double job_timeout_s = 600;
  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

/** One action of the run. */
struct ClearingAction {
  int n = 0;  ///< 1-based
  std::string facets_id;
  int facet = 0;
  int facets_on_table = 0;  ///< object facets seen when it was chosen
  std::string action;       ///< "grasp", "push", "pull"
  std::string job_id;
  std::string object;  ///< what physics says it acted on
  std::string status;  ///< the compliant outcome's status ("success", ...)
  std::string reason;
  /** Wall time from the snapshot to the job's end (perception, planning, motion), s. */
  double time_s = 0;
  double perception_ms = 0;
  double sim_time_s = 0;  ///< simulated time of the motion
};

/** Where a run stands. */
struct ClearingState {
  /**
   * "idle", "running", "stopping" (Stop was asked: the current action is being cancelled),
   * "done" (no facet left), "stopped" (asked, or a limit: see message).
   */
  std::string state = "idle";
  /** Grows with every change, across runs: of two copies the larger seq is newer. */
  int64_t seq = 0;
  std::string message;
  std::vector<ClearingAction> actions;
  int remaining_facets = -1;  ///< object facets in the latest detection (-1 before any)
  std::string facets_id;      ///< the latest detection
  std::string snapshot_id;
  double elapsed_s = 0;
};

/**
 * Runs clearing runs on their own thread over a workstation, its robot executor and facet
 * service (all must outlive it). One run at a time. `on_change` is called (on the task's
 * thread) after every step. Thread-safe.
 */
class ClearingTask {
 public:
  using Callback = std::function<void(const ClearingState&)>;
  ClearingTask(Workstation& workstation, RobotExecutor& executor, FacetService& facets,
               Callback on_change = {});
  /** Stops a run in progress (its job is cancelled) and joins the thread. */
  ~ClearingTask();
  ClearingTask(const ClearingTask&) = delete;
  ClearingTask& operator=(const ClearingTask&) = delete;

  /** Starts a run. Throws ServiceError kConflict "bad_state" while one runs; std::invalid_argument
   * for params.
   */
  ClearingState Start(const ClearingParams& params);
  /**
   * Stops the run now: the state becomes "stopping", the running action's job is cancelled
   * (the arm holds where it is), then "stopped". No-op when none runs.
   */
  ClearingState Stop();
  ClearingState State() const;
  /** Stops a run and joins its thread: call before the executor or workstation goes. */
  void Shutdown();
  /** Blocks until no run is in progress; false on timeout. */
  bool Wait(double timeout_s) const;

 private:
  void Run(ClearingParams params);
  /** One snapshot, detection and action; false when the run ends. */
  bool Step(const ClearingParams& params, std::vector<Eigen::Vector3d>& failed_grasps,
            int& failures_in_row);
  /** Whether a step may start (not stopped, under max_actions, the robot idle); else ends the
   * run (Finish) and returns false. */
  bool ReadyForStep(const ClearingParams& params);
  /** Submits `job` as the running action (job_id_), waits for the executor and returns the
   * job's end (none when it is gone); `job_id` is the submitted job's id. */
  std::optional<JobInfo> SubmitAndWait(const JobRequest& job, double timeout_s,
                                       std::string& job_id);
  /** Counts the action's failure (where it failed), appends it to the state and publishes;
   * false (after Finish) when max_failures_in_row is reached. */
  bool Record(const ClearingParams& params, ClearingAction a, const Eigen::Vector3d& acted_at,
              std::vector<Eigen::Vector3d>& failed_grasps, int& failures_in_row);
  void Finish(const std::string& state, const std::string& message);
  /** Numbers the state (seq) and calls on_change with it. */
  void Publish();
  /** A run is in progress (running or stopping); under mu_. */
  bool ActiveLocked() const { return state_.state == "running" || state_.state == "stopping"; }

  Workstation& ws_;
  RobotExecutor& ex_;
  FacetService& facets_;
  Callback on_change_;
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  ClearingState state_;  // guarded
  bool stop_ = false;    // guarded
  std::string job_id_;   // guarded: the running action's job
  /** Where pushes and pulls failed in this run, by kind (the run's thread only). */
  std::map<std::string, std::vector<Eigen::Vector3d>> failed_moves_;
  std::thread thread_;
};

}  // namespace tandem::app

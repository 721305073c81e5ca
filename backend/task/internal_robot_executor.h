#pragma once
/**
 * @file The state of a RobotExecutor (its pimpl), shared by robot_executor.cc (the queue, the
 * worker thread, submit / confirm / cancel / e-stop) and robot_jobs.cc (running one job: its
 * preview and confirmation, progress and pacing, its end). Private to tandem_task.
 */

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "task/robot_executor.h"

namespace tandem::task {
namespace internal {

using Clock = std::chrono::steady_clock;

inline int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Job {
  JobInfo info;
  CancelToken cancel = CancelToken::Make();
  bool confirmed = false;
};

// The phases a compliant action goes through, in order (CompliantPhase names).
inline std::vector<std::string> CompliantPhases(const CompliantRequest& r) {
  if (r.action == "grasp") {
    std::vector<std::string> p = {"launch", "guarded_move", "close", "lift"};
    if (r.drop_W) p.insert(p.end(), {"transport", "drop"});
    p.push_back("home");
    return p;
  }
  return {"launch", "guarded_move", "push", "retreat", "home"};
}

inline std::vector<std::string> StagesOf(const JobRequest& r) {
  if (r.motion) return {MotionKindName(r.motion->kind)};
  if (r.fetch) return FetchStages(*r.fetch);
  if (r.compliant) return CompliantPhases(*r.compliant);
  std::vector<std::string> stages;
  stages.reserve(planning::kNumPickStages);
  for (int i = 0; i < planning::kNumPickStages; ++i) {
    stages.push_back(planning::PickStageName(static_cast<planning::PickStage>(i)));
  }
  return stages;
}

/** Where a job that ran ended, by its outcome: the first stage that did not finish. */
struct EndPoint {
  std::string stage;                   ///< "" = keep the job's current stage
  std::vector<std::string> recovered;  ///< recovery moves done after a failure
};

inline EndPoint EndOf(const PickOutcome& o) {
  EndPoint e;
  for (const auto& st : o.stages) {
    if (st.status != StageStatus::kDone && st.status != StageStatus::kSkipped) {
      e.stage = st.name;
      break;
    }
  }
  return e;
}

inline EndPoint EndOf(const CompliantOutcome& o) {
  EndPoint e;
  for (const auto& ph : o.phases) {
    if (ph.recovery) {
      if (ph.status == PhaseStatus::kDone) e.recovered.push_back(ph.name);
    } else if (e.stage.empty() &&
               (ph.status == PhaseStatus::kFailed || ph.status == PhaseStatus::kCancelled)) {
      e.stage = ph.name;
    }
  }
  return e;
}

inline EndPoint EndOf(const MotionOutcome& o) { return {o.kind, {}}; }

inline EndPoint EndOf(const FetchOutcome& o) {
  EndPoint e;
  for (const auto& st : o.stages) {
    if (st.status != PhaseStatus::kDone) e.stage = st.name;
  }
  return e;
}

}  // namespace internal

struct RobotExecutor::Impl {
  RobotExecutorParams params;
  std::unique_ptr<PickRunner> runner;
  JobCallback on_job;
  WorldCallback on_world;

  mutable std::mutex mu;
  std::condition_variable cv;                       // work arrived, confirmation, cancel, stop
  mutable std::condition_variable idle_cv;          // a job changed state
  std::deque<std::shared_ptr<internal::Job>> jobs;  // every job kept, oldest first
  bool estop = false;
  bool stop = false;
  int counter = 0;
  WorldState world;
  /** RobotExecutor::SetLook's hooks, handed to the runner before the next job (under mu). */
  std::optional<LookHooks> look;
  /** SetFrames' source and params for fetch jobs (under mu). */
  FrameSource frames;
  FetchParams fetch_params;
  std::thread thread;

  void Loop();
  void Process(const std::shared_ptr<internal::Job>& job);
  void ProcessCompliant(const std::shared_ptr<internal::Job>& job);
  void ProcessMotion(const std::shared_ptr<internal::Job>& job);
  void ProcessFetch(const std::shared_ptr<internal::Job>& job);
  /**
   * Publishes a confirm_first job's preview and, when it is ok, holds the robot until the
   * operator confirms (true: it runs now) or cancels / the e-stop / a stop ends it (false).
   */
  bool AwaitConfirmation(const std::shared_ptr<internal::Job>& job, const PickPreview& preview);
  /**
   * Ends a job that ran: publishes the final world (before the job ends, so waiters see it),
   * stores the outcome in `slot` and sets done / failed / cancelled from it.
   */
  template <typename Outcome>
  void End(const std::shared_ptr<internal::Job>& job, Outcome outcome,
           std::optional<Outcome> JobInfo::*slot) {
    PublishWorld(runner->world().time_s());
    {
      std::lock_guard<std::mutex> lock(mu);
      job->info.sim_time_s = outcome.sim_time_s;
      const bool cancelled =
          outcome.status == decltype(outcome.status)::kCancelled || job->cancel.cancelled();
      const JobState end = cancelled           ? JobState::kCancelled
                           : outcome.success() ? JobState::kDone
                                               : JobState::kFailed;
      if (end == JobState::kDone) job->info.progress = 1.0;
      const std::string reason = end == JobState::kFailed ? outcome.reason : std::string();
      // The bar and the outcome say the same: the stage where it failed or was cancelled.
      internal::EndPoint at = internal::EndOf(outcome);
      if (end != JobState::kDone && !at.stage.empty()) job->info.stage = at.stage;
      if (end == JobState::kFailed) job->info.failed_stage = job->info.stage;
      job->info.recovered = std::move(at.recovered);
      job->info.recovery_stage.clear();
      job->info.*slot = std::move(outcome);
      SetState(*job, end, reason);
    }
    Notify(*job);
  }
  /**
   * The progress callback of a running job: paces the physics (sim_speed), publishes the
   * world, and reports `label` with `fraction` of the whole job.
   */
  std::function<void(const PickProgress&)> Progress(
      const std::shared_ptr<internal::Job>& job,
      std::function<std::pair<std::string, double>(const PickProgress&)> stage_of);
  /** Sets a job's state (under mu); terminal states stamp the finish time. */
  void SetState(internal::Job& job, JobState state, const std::string& message = "");
  /** Calls on_job with a copy taken under the lock. */
  void Notify(const internal::Job& job);
  void PublishWorld(double sim_time_s);
  void Trim();
  bool Busy() const;
  std::shared_ptr<internal::Job> FindLocked(const std::string& id) const;
};

}  // namespace tandem::task

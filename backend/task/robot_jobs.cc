// RobotExecutor::Impl running one job: the progress callback (pacing the physics to wall time,
// publishing the world, the stage and fraction of the job), the preview and the operator's
// confirmation, and each kind of job (pick, compliant action, recovery motion) to its end.
#include <algorithm>
#include <chrono>
#include <mutex>
#include <thread>
#include <utility>

#include "task/internal_robot_executor.h"

namespace tandem::task {

using internal::Clock;
using internal::CompliantPhases;
using internal::Job;

std::function<void(const PickProgress&)> RobotExecutor::Impl::Progress(
    const std::shared_ptr<Job>& job,
    std::function<std::pair<std::string, double>(const PickProgress&)> stage_of) {
  struct Pace {
    Clock::time_point wall0 = Clock::now(), last_world{}, last_note{};
    double sim0 = 0;
    std::string last_stage;
  };
  auto pace = std::make_shared<Pace>();  // shared by the copies of the callback
  pace->sim0 = runner->world().time_s();
  const double world_period = 1.0 / params.world_rate_hz;
  return [this, job, pace, world_period, stage_of = std::move(stage_of)](const PickProgress& p) {
    const double t_sim = p.sim_time_s - pace->sim0;
    if (params.sim_speed > 0) {
      // Pace like the real robot: never ahead of wall time (by at most one tick).
      const auto due = pace->wall0 + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(t_sim / params.sim_speed));
      if (due > Clock::now() && !job->cancel.cancelled()) std::this_thread::sleep_until(due);
    }
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - pace->last_world).count() >= world_period) {
      pace->last_world = now;
      PublishWorld(p.sim_time_s);
    }
    const auto [stage, total] = stage_of(p);
    bool note = false;
    {
      std::lock_guard<std::mutex> lock(mu);
      if (p.recovery) {
        // The action failed at the stage it was in; what moves now recovers from it.
        if (job->info.failed_stage.empty()) job->info.failed_stage = job->info.stage;
        job->info.recovery_stage = p.label;
      } else {
        job->info.stage = stage;
        job->info.progress = std::max(job->info.progress, total);
      }
      job->info.sim_time_s = t_sim;
      ++job->info.seq;
      const std::string shown = p.recovery ? "recovery:" + p.label : stage;
      note = shown != pace->last_stage ||
             std::chrono::duration<double>(now - pace->last_note).count() >= 0.1;
      if (note) pace->last_stage = shown;
    }
    if (note) {
      pace->last_note = now;
      Notify(*job);
    }
  };
}

bool RobotExecutor::Impl::AwaitConfirmation(const std::shared_ptr<Job>& job,
                                            const PickPreview& pv) {
  bool awaiting = false;
  {
    std::unique_lock<std::mutex> lock(mu);
    job->info.preview = pv;
    if (job->cancel.cancelled()) {
      SetState(*job, JobState::kCancelled);
    } else if (!pv.ok()) {
      SetState(*job, JobState::kFailed, pv.reason);
    } else {
      SetState(*job, JobState::kAwaitingConfirmation);
      awaiting = true;
    }
  }
  Notify(*job);
  if (!awaiting) return false;
  std::unique_lock<std::mutex> lock(mu);  // Confirm may already have run: see the predicate
  cv.wait(lock, [&] { return stop || job->confirmed || job->cancel.cancelled(); });
  if (stop || job->cancel.cancelled()) {
    // Cancel and the e-stop end an awaiting job themselves; a stop ends it here.
    if (IsTerminal(job->info.state)) return false;
    SetState(*job, JobState::kCancelled, "the executor stopped");
    lock.unlock();
    Notify(*job);
    return false;
  }
  if (job->info.state != JobState::kRunning) SetState(*job, JobState::kRunning);
  lock.unlock();
  Notify(*job);
  return true;
}

void RobotExecutor::Impl::ProcessMotion(const std::shared_ptr<Job>& job) {
  MotionRequest request;
  {
    std::lock_guard<std::mutex> lock(mu);
    request = *job->info.request.motion;
  }
  auto progress = Progress(job, [](const PickProgress& p) {
    return std::make_pair(p.label, std::clamp(p.stage_fraction, 0.0, 1.0));
  });
  End(job, runner->RunMotion(request, job->cancel, progress), &JobInfo::motion_outcome);
}

void RobotExecutor::Impl::ProcessCompliant(const std::shared_ptr<Job>& job) {
  CompliantRequest request;
  bool confirm_first = false;
  std::shared_ptr<const PlanningWorld> planning;
  {
    std::lock_guard<std::mutex> lock(mu);
    request = *job->info.request.compliant;
    confirm_first = job->info.request.confirm_first;
    planning = job->info.request.planning;
  }
  if (planning) runner->SetPlanningWorld(*planning);
  if (confirm_first && !AwaitConfirmation(job, runner->PreviewCompliant(request, job->cancel))) {
    return;
  }
  const std::vector<std::string> phases = CompliantPhases(request);
  auto progress = Progress(job, [phases](const PickProgress& p) {
    const auto it = std::find(phases.begin(), phases.end(), p.label);
    const double i = it == phases.end() ? 0.0 : static_cast<double>(it - phases.begin());
    const double f = it == phases.end() ? 0.0 : std::clamp(p.stage_fraction, 0.0, 1.0);
    return std::make_pair(p.label, (i + f) / static_cast<double>(phases.size()));
  });
  CompliantOutcome outcome = runner->RunCompliant(request, job->cancel, progress);
  End(job, std::move(outcome), &JobInfo::compliant_outcome);
}

void RobotExecutor::Impl::ProcessFetch(const std::shared_ptr<Job>& job) {
  FetchRequest request;
  FrameSource frames;
  FetchParams fp;
  std::vector<std::string> stages;
  {
    std::lock_guard<std::mutex> lock(mu);
    request = *job->info.request.fetch;
    frames = this->frames;
    fp = fetch_params;
    stages = job->info.stages;
  }
  if (!frames) {
    FetchOutcome o;
    o.status = FetchStatus::kNoTable;
    o.reason = "no camera: the executor has no frame source for fetch jobs (SetFrames)";
    End(job, std::move(o), &JobInfo::fetch_outcome);
    return;
  }
  // The frame is rendered from the published state: publish the head where it is first.
  const FrameSource published = [this, frames](const std::vector<double>& q) {
    PublishWorld(runner->world().time_s());
    return frames(q);
  };
  // The bar: the fetch stage's share of the job, and the motion's fraction within it.
  struct At {
    int index = 0, count = 1;
    bool stages_known = false;
  };
  auto at = std::make_shared<At>();
  at->count = static_cast<int>(stages.size());
  auto progress = Progress(job, [at](const PickProgress& p) {
    const double f = std::clamp(p.stage_fraction, 0.0, 1.0);
    return std::make_pair(p.label, (at->index + f) / std::max(1, at->count));
  });
  FetchBack fetch(*runner, published, fp);
  FetchOutcome outcome = fetch.Run(request, job->cancel, [&](const FetchProgress& fpg) {
    PickProgress p = fpg.motion;
    if (fpg.strategy != 0 && !at->stages_known) {
      at->stages_known = true;
      // The strategy is chosen: the job's stages become that strategy's.
      FetchRequest chosen = request;
      chosen.strategy = fpg.strategy;
      std::lock_guard<std::mutex> lock(mu);
      job->info.stages = FetchStages(chosen);
    }
    at->count = fpg.stage_count;
    at->index = fpg.stage_index;
    if (p.label.empty()) p.sim_time_s = runner->world().time_s();
    if (!p.recovery) p.label = fpg.stage;
    progress(p);
  });
  End(job, std::move(outcome), &JobInfo::fetch_outcome);
}

void RobotExecutor::Impl::Process(const std::shared_ptr<Job>& job) {
  std::optional<LookHooks> hooks;
  {
    std::lock_guard<std::mutex> lock(mu);
    hooks.swap(look);
  }
  if (hooks) {
    // The look's frame is rendered from the published state: publish the head where it is.
    if (auto take = hooks->look) {
      hooks->look = [this, take](const std::vector<double>& q) {
        PublishWorld(runner->world().time_s());
        return take(q);
      };
    }
    runner->SetLook(std::move(*hooks));
  }
  if (job->info.request.motion) {
    ProcessMotion(job);
    return;
  }
  if (job->info.request.compliant) {
    ProcessCompliant(job);
    return;
  }
  if (job->info.request.fetch) {
    ProcessFetch(job);
    return;
  }
  PickRequest pick;
  std::shared_ptr<const PlanningWorld> planning;
  {
    std::lock_guard<std::mutex> lock(mu);
    pick = job->info.request.pick;
    planning = job->info.request.planning;
  }
  if (planning) runner->SetPlanningWorld(*planning);
  if (job->info.request.confirm_first) {
    const PickPreview pv = runner->Preview(pick, job->cancel);
    if (!AwaitConfirmation(job, pv)) return;
    // Run what was previewed: the same grasp from the same state plans the same path.
    if (!pick.X_WG && !pv.drive_first) pick.grasp_index = pv.grasp_index;
    std::lock_guard<std::mutex> lock(mu);
    job->info.request.pick = pick;
  }

  auto progress = Progress(job, [](const PickProgress& p) {
    // The drive before a back-row pick is its own stage; the bar starts after it.
    if (p.label == "drive") return std::make_pair(std::string("drive"), 0.0);
    const double total = (static_cast<int>(p.stage) + std::clamp(p.stage_fraction, 0.0, 1.0)) /
                         planning::kNumPickStages;
    return std::make_pair(std::string(planning::PickStageName(p.stage)), total);
  });
  PickOutcome outcome = runner->Run(pick, job->cancel, progress);
  End(job, std::move(outcome), &JobInfo::outcome);
}

}  // namespace tandem::task

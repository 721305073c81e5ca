#include "app/robot_executor.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>

#include "common/log.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;

int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Job {
  JobInfo info;
  CancelToken cancel = CancelToken::Make();
  bool confirmed = false;
};

}  // namespace

const char* JobStateName(JobState state) {
  switch (state) {
    case JobState::kQueued:
      return "queued";
    case JobState::kPlanning:
      return "planning";
    case JobState::kAwaitingConfirmation:
      return "awaiting_confirmation";
    case JobState::kRunning:
      return "running";
    case JobState::kDone:
      return "done";
    case JobState::kFailed:
      return "failed";
    case JobState::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

bool IsTerminal(JobState state) {
  return state == JobState::kDone || state == JobState::kFailed || state == JobState::kCancelled;
}

const char* JobKindName(const JobRequest& request) {
  if (request.motion) return "motion";
  if (request.compliant) return "compliant";
  return "pick";
}

namespace {

// The phases a compliant action goes through, in order (CompliantPhase names).
std::vector<std::string> CompliantPhases(const CompliantRequest& r) {
  if (r.action == "grasp") {
    std::vector<std::string> p = {"launch", "guarded_move", "close", "lift"};
    if (r.drop_W) p.insert(p.end(), {"transport", "drop"});
    p.push_back("home");
    return p;
  }
  return {"launch", "guarded_move", "push", "retreat", "home"};
}

std::vector<std::string> StagesOf(const JobRequest& r) {
  if (r.motion) return {MotionKindName(r.motion->kind)};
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

EndPoint EndOf(const PickOutcome& o) {
  EndPoint e;
  for (const auto& st : o.stages) {
    if (st.status != "done" && st.status != "skipped") {
      e.stage = st.name;
      break;
    }
  }
  return e;
}

EndPoint EndOf(const CompliantOutcome& o) {
  EndPoint e;
  for (const auto& ph : o.phases) {
    if (ph.recovery) {
      if (ph.status == "done") e.recovered.push_back(ph.name);
    } else if (e.stage.empty() && (ph.status == "failed" || ph.status == "cancelled")) {
      e.stage = ph.name;
    }
  }
  return e;
}

EndPoint EndOf(const MotionOutcome& o) { return {o.kind, {}}; }

}  // namespace

struct RobotExecutor::Impl {
  RobotExecutorParams params;
  std::vector<std::string> object_names;
  std::unique_ptr<PickRunner> runner;
  JobCallback on_job;
  WorldCallback on_world;

  mutable std::mutex mu;
  std::condition_variable cv;               // work arrived, confirmation, cancel, stop
  mutable std::condition_variable idle_cv;  // a job changed state
  std::deque<std::shared_ptr<Job>> jobs;    // every job kept, oldest first
  bool estop = false;
  bool stop = false;
  int counter = 0;
  WorldState world;
  std::thread thread;

  void Loop();
  void Process(const std::shared_ptr<Job>& job);
  void ProcessCompliant(const std::shared_ptr<Job>& job);
  void ProcessMotion(const std::shared_ptr<Job>& job);
  /**
   * Publishes a confirm_first job's preview and, when it is ok, holds the robot until the
   * operator confirms (true: it runs now) or cancels / the e-stop / a stop ends it (false).
   */
  bool AwaitConfirmation(const std::shared_ptr<Job>& job, const PickPreview& preview);
  /**
   * Ends a job that ran: publishes the final world (before the job ends, so waiters see it),
   * stores the outcome in `slot` and sets done / failed / cancelled from it.
   */
  template <typename Outcome>
  void End(const std::shared_ptr<Job>& job, Outcome outcome,
           std::optional<Outcome> JobInfo::*slot) {
    PublishWorld(runner->world().time_s());
    {
      std::lock_guard<std::mutex> lock(mu);
      job->info.sim_time_s = outcome.sim_time_s;
      const bool cancelled = outcome.status == "cancelled" || job->cancel.cancelled();
      const JobState end = cancelled           ? JobState::kCancelled
                           : outcome.success() ? JobState::kDone
                                               : JobState::kFailed;
      if (end == JobState::kDone) job->info.progress = 1.0;
      const std::string reason = end == JobState::kFailed ? outcome.reason : std::string();
      // The bar and the outcome say the same: the stage where it failed or was cancelled.
      EndPoint at = EndOf(outcome);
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
      const std::shared_ptr<Job>& job,
      std::function<std::pair<std::string, double>(const PickProgress&)> stage_of);
  /** Sets a job's state (under mu); terminal states stamp the finish time. */
  void SetState(Job& job, JobState state, const std::string& message = "");
  /** Calls on_job with a copy taken under the lock. */
  void Notify(const Job& job);
  void PublishWorld(double sim_time_s);
  void Trim();
  bool Busy() const;
  std::shared_ptr<Job> FindLocked(const std::string& id) const;
};

void RobotExecutor::Impl::SetState(Job& job, JobState state, const std::string& message) {
  job.info.state = state;
  ++job.info.seq;
  if (!message.empty()) job.info.message = message;
  if (state == JobState::kRunning || state == JobState::kPlanning) {
    if (job.info.started_unix_ms == 0) job.info.started_unix_ms = NowUnixMs();
  }
  if (IsTerminal(state)) job.info.finished_unix_ms = NowUnixMs();
  idle_cv.notify_all();
}

void RobotExecutor::Impl::Notify(const Job& job) {
  if (!on_job) return;
  JobInfo copy;
  {
    std::lock_guard<std::mutex> lock(mu);
    copy = job.info;
  }
  on_job(copy);
}

void RobotExecutor::Impl::PublishWorld(double sim_time_s) {
  WorldState w;
  w.q = runner->world().joint_positions();
  w.X_WO = runner->world().ObjectPoses();
  w.sim_time_s = sim_time_s;
  {
    std::lock_guard<std::mutex> lock(mu);
    world = w;
  }
  if (on_world) on_world(w);
}

void RobotExecutor::Impl::Trim() {
  int finished = 0;
  for (const auto& j : jobs) finished += IsTerminal(j->info.state) ? 1 : 0;
  for (auto it = jobs.begin(); it != jobs.end() && finished > params.keep_finished;) {
    if (IsTerminal((*it)->info.state)) {
      it = jobs.erase(it);
      --finished;
    } else {
      ++it;
    }
  }
}

bool RobotExecutor::Impl::Busy() const {
  for (const auto& j : jobs) {
    const JobState s = j->info.state;
    if (s == JobState::kQueued || s == JobState::kPlanning || s == JobState::kRunning) return true;
  }
  return false;
}

std::shared_ptr<Job> RobotExecutor::Impl::FindLocked(const std::string& id) const {
  for (const auto& j : jobs) {
    if (j->info.id == id) return j;
  }
  return nullptr;
}

void RobotExecutor::Impl::Loop() {
  // Objects settle before the operator's first snapshot (issue 4, item 1).
  runner->Settle();
  PublishWorld(runner->world().time_s());
  while (true) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] {
        if (stop) return true;
        return std::any_of(jobs.begin(), jobs.end(),
                           [](const auto& j) { return j->info.state == JobState::kQueued; });
      });
      if (stop) return;
      for (const auto& j : jobs) {
        if (j->info.state == JobState::kQueued) {
          job = j;
          break;
        }
      }
      const bool plan_first = job->info.request.confirm_first && !job->info.request.motion;
      SetState(*job, plan_first ? JobState::kPlanning : JobState::kRunning);
    }
    Notify(*job);
    try {
      Process(job);
    } catch (const std::exception& e) {
      // A defect, not an outcome: the job fails with the message and the robot keeps serving.
      TANDEM_LOG(kError, "job " << job->info.id << " threw: " << e.what());
      PublishWorld(runner->world().time_s());
      {
        std::lock_guard<std::mutex> lock(mu);
        SetState(*job, JobState::kFailed, std::string("internal error: ") + e.what());
      }
      Notify(*job);
    }
    std::lock_guard<std::mutex> lock(mu);
    Trim();
  }
}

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
  {
    std::lock_guard<std::mutex> lock(mu);
    request = *job->info.request.compliant;
    confirm_first = job->info.request.confirm_first;
  }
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
  if (outcome.status.empty()) {
    // A defect, not an outcome: the operator still learns how far the action got.
    outcome.status = "failed";
    outcome.reason =
        "the action ended without a status after its " +
        (outcome.phases.empty() ? std::string("start") : outcome.phases.back().name + " phase");
  }
  End(job, std::move(outcome), &JobInfo::compliant_outcome);
}

void RobotExecutor::Impl::Process(const std::shared_ptr<Job>& job) {
  if (job->info.request.motion) {
    ProcessMotion(job);
    return;
  }
  if (job->info.request.compliant) {
    ProcessCompliant(job);
    return;
  }
  PickRequest pick;
  {
    std::lock_guard<std::mutex> lock(mu);
    pick = job->info.request.pick;
  }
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

RobotExecutor::RobotExecutor(const scene::Scene& scene, const scene::RobotModel& robot,
                             const std::vector<double>& q_home, RobotExecutorParams params,
                             JobCallback on_job, WorldCallback on_world)
    : impl_(std::make_unique<Impl>()) {
  if (params.max_queued < 1 || !(params.sim_speed >= 0) || !(params.world_rate_hz > 0) ||
      params.keep_finished < 1) {
    throw std::invalid_argument(
        "RobotExecutorParams: max_queued (" + std::to_string(params.max_queued) +
        ") and keep_finished (" + std::to_string(params.keep_finished) +
        ") must be >= 1, sim_speed (" + std::to_string(params.sim_speed) +
        ") >= 0, world_rate_hz (" + std::to_string(params.world_rate_hz) + ") > 0");
  }
  Impl& m = *impl_;
  m.params = std::move(params);
  for (const auto& o : scene.objects) m.object_names.push_back(o.name);
  // The planning joints the robot has (an arm on a table has no torso).
  m.runner = std::make_unique<PickRunner>(scene, robot, q_home,
                                          PickRunnerParamsFor(robot, m.params.runner));
  m.on_job = std::move(on_job);
  m.on_world = std::move(on_world);
  m.world.q = m.runner->world().joint_positions();
  m.world.X_WO = m.runner->world().ObjectPoses();
  m.thread = std::thread([&m] { m.Loop(); });
}

RobotExecutor::~RobotExecutor() {
  Impl& m = *impl_;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    m.stop = true;
    for (const auto& j : m.jobs) {
      if (!IsTerminal(j->info.state)) j->cancel.Cancel();
    }
  }
  m.cv.notify_all();
  m.thread.join();
}

JobInfo RobotExecutor::Submit(const JobRequest& request) {
  Impl& m = *impl_;
  if (!request.compliant && !request.motion &&
      std::find(m.object_names.begin(), m.object_names.end(), request.pick.object) ==
          m.object_names.end()) {
    std::string names;
    for (const auto& n : m.object_names) names += (names.empty() ? "" : ", ") + n;
    throw JobRefused("invalid_field",
                     "object: no object '" + request.pick.object + "' (objects: " + names + ")",
                     "object");
  }
  auto job = std::make_shared<Job>();
  JobInfo queued;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    if (m.estop) {
      throw JobRefused("estop_engaged",
                       "the e-stop is engaged: release it (POST /api/v1/estop/release) first");
    }
    int waiting = 0;
    for (const auto& j : m.jobs) waiting += j->info.state == JobState::kQueued ? 1 : 0;
    if (waiting >= m.params.max_queued) {
      throw JobRefused("queue_full", "the queue holds " + std::to_string(waiting) +
                                         " jobs, the most it takes (max_queued)");
    }
    char id[24];
    std::snprintf(id, sizeof id, "job-%04d", ++m.counter);
    job->info.id = id;
    job->info.request = request;
    job->info.stages = StagesOf(request);
    job->info.seq = 1;
    job->info.created_unix_ms = NowUnixMs();
    m.jobs.push_back(job);
    queued = job->info;  // as queued: the executor may take it up as soon as the lock goes
    m.idle_cv.notify_all();
  }
  m.cv.notify_all();
  m.Notify(*job);
  return queued;
}

JobInfo RobotExecutor::Confirm(const std::string& id) {
  Impl& m = *impl_;
  std::shared_ptr<Job> job;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    job = m.FindLocked(id);
    if (!job) throw JobRefused("not_found", "no job '" + id + "'", "id");
    if (job->info.state != JobState::kAwaitingConfirmation) {
      throw JobRefused("bad_state", "job " + id + " is " + JobStateName(job->info.state) +
                                        ", only an awaiting_confirmation job can be confirmed");
    }
    job->confirmed = true;
    m.SetState(*job, JobState::kRunning);  // at once: waiters see it busy from here
  }
  m.cv.notify_all();
  std::lock_guard<std::mutex> lock(m.mu);
  return job->info;
}

JobInfo RobotExecutor::Cancel(const std::string& id) {
  Impl& m = *impl_;
  std::shared_ptr<Job> job;
  bool notify = false;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    job = m.FindLocked(id);
    if (!job) throw JobRefused("not_found", "no job '" + id + "'", "id");
    if (IsTerminal(job->info.state)) {
      throw JobRefused("bad_state",
                       "job " + id + " is already " + std::string(JobStateName(job->info.state)));
    }
    job->info.message = "cancelled by the operator";
    job->cancel.Cancel();
    // Not moving: ends now. Planning and running jobs end within a control tick.
    if (job->info.state == JobState::kQueued ||
        job->info.state == JobState::kAwaitingConfirmation) {
      m.SetState(*job, JobState::kCancelled);
      notify = true;
    }
  }
  m.cv.notify_all();
  if (notify) m.Notify(*job);
  std::lock_guard<std::mutex> lock(m.mu);
  return job->info;
}

void RobotExecutor::EngageEStop(const std::string& reason) {
  Impl& m = *impl_;
  std::vector<std::shared_ptr<Job>> changed;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    m.estop = true;
    for (const auto& j : m.jobs) {
      if (IsTerminal(j->info.state)) continue;
      j->info.message = reason;
      j->cancel.Cancel();
      if (j->info.state == JobState::kQueued || j->info.state == JobState::kAwaitingConfirmation) {
        m.SetState(*j, JobState::kCancelled);
        changed.push_back(j);
      }
    }
  }
  m.cv.notify_all();
  TANDEM_LOG(kWarning, "e-stop engaged: " << reason);
  for (const auto& j : changed) m.Notify(*j);
}

void RobotExecutor::ReleaseEStop() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  if (m.estop) TANDEM_LOG(kInfo, "e-stop released");
  m.estop = false;
}

bool RobotExecutor::estop_engaged() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->estop;
}

std::optional<JobInfo> RobotExecutor::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  const auto job = impl_->FindLocked(id);
  if (!job) return std::nullopt;
  return job->info;
}

std::vector<JobInfo> RobotExecutor::List() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  std::vector<JobInfo> out;
  for (const auto& j : impl_->jobs) out.push_back(j->info);
  return out;
}

WorldState RobotExecutor::World() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->world;
}

std::vector<std::string> RobotExecutor::ObjectNames() const { return impl_->object_names; }

uint64_t RobotExecutor::robot_commands() const { return impl_->runner->world().command_count(); }

std::vector<std::string> RobotExecutor::JogJoints() const { return impl_->runner->JogJoints(); }

bool RobotExecutor::WaitIdle(double timeout_s) const {
  std::unique_lock<std::mutex> lock(impl_->mu);
  return impl_->idle_cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                 [&] { return !impl_->Busy(); });
}

}  // namespace tandem::app

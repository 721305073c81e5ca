#include "task/robot_executor.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>
#include <utility>

#include "common/log.h"
#include "sim/sensor_scene.h"
#include "task/internal_robot_executor.h"

namespace tandem::task {

using internal::Job;
using internal::NowUnixMs;
using internal::StagesOf;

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
  if (request.fetch) return "fetch";
  if (request.compliant) return "compliant";
  return "pick";
}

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
  w.X_WO = sim::SensorScenePoses(runner->world());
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
  // The planning joints the robot has (an arm on a table has no torso).
  m.runner = std::make_unique<PickRunner>(scene, robot, q_home,
                                          PickRunnerParamsFor(robot, m.params.runner));
  m.on_job = std::move(on_job);
  m.on_world = std::move(on_world);
  // The simulated scene comes to rest before the camera sees it or an operator acts on it.
  m.runner->Settle();
  m.world.q = m.runner->world().joint_positions();
  m.world.X_WO = sim::SensorScenePoses(m.runner->world());
  m.thread = std::thread([&m] { m.Loop(); });
}

void RobotExecutor::SetLook(LookHooks hooks) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->look = std::move(hooks);
}

void RobotExecutor::SetFrames(FrameSource frames, FetchParams params) {
  params.Validate();
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->frames = std::move(frames);
  impl_->fetch_params = params;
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
  const bool pick = !request.compliant && !request.motion && !request.fetch;
  if (request.fetch && request.fetch->strategy &&
      (*request.fetch->strategy < 1 || *request.fetch->strategy > 3)) {
    throw ServiceError(ErrorKind::kBadInput, "strategy",
                       "strategy: " + std::to_string(*request.fetch->strategy) +
                           " is not 1, 2 or 3 (or leave it out: eq. (1) chooses)");
  }
  if (pick && !request.pick.perceived_object) {
    throw ServiceError(ErrorKind::kBadInput, "perceived_object",
                       "perceived_object: a pick names the perceived object it picks (an id of "
                       "its planning world, GET /api/v1/world)");
  }
  if (pick && (!request.planning || request.planning->FindId(*request.pick.perceived_object) < 0)) {
    throw ServiceError(ErrorKind::kBadInput, "perceived_object",
                       "perceived_object: " + std::to_string(*request.pick.perceived_object) +
                           " is not in the job's planning world");
  }
  auto job = std::make_shared<Job>();
  JobInfo queued;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    if (m.estop) {
      throw ServiceError(ErrorKind::kConflict, "",
                         "the e-stop is engaged: release it (POST /api/v1/estop/release) first",
                         "estop_engaged");
    }
    int waiting = 0;
    for (const auto& j : m.jobs) waiting += j->info.state == JobState::kQueued ? 1 : 0;
    if (waiting >= m.params.max_queued) {
      throw ServiceError(
          ErrorKind::kBusy, "",
          "the queue holds " + std::to_string(waiting) + " jobs, the most it takes (max_queued)",
          "queue_full");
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
    if (!job) throw ServiceError(ErrorKind::kNotFound, "id", "no job '" + id + "'");
    if (job->info.state != JobState::kAwaitingConfirmation) {
      throw ServiceError(ErrorKind::kConflict, "",
                         "job " + id + " is " + JobStateName(job->info.state) +
                             ", only an awaiting_confirmation job can be confirmed",
                         "bad_state");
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
    if (!job) throw ServiceError(ErrorKind::kNotFound, "id", "no job '" + id + "'");
    if (IsTerminal(job->info.state)) {
      throw ServiceError(ErrorKind::kConflict, "",
                         "job " + id + " is already " + std::string(JobStateName(job->info.state)),
                         "bad_state");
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

uint64_t RobotExecutor::robot_commands() const { return impl_->runner->world().command_count(); }

std::vector<std::string> RobotExecutor::JogJoints() const { return impl_->runner->JogJoints(); }

bool RobotExecutor::WaitIdle(double timeout_s) const {
  std::unique_lock<std::mutex> lock(impl_->mu);
  return impl_->idle_cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                 [&] { return !impl_->Busy(); });
}

}  // namespace tandem::task

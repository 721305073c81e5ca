#include "app/clearing_task.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/log.h"
#include "common/snapshot.h"
#include "common/stopwatch.h"
#include "perception/points_target.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;
using perception::Facet;

const perception::FacetAction* Find(const Facet& f, const std::string& kind) {
  for (const auto& a : f.actions) {
    if (a.kind == kind) return &a;
  }
  return nullptr;
}

bool Offers(const Facet& f, const std::string& kind) {
  const auto* a = Find(f, kind);
  return a != nullptr && a->feasible;
}

// Facets of objects on the table: not the support, above it, over the support's perceived top
// (not the bin, the floor or the robot) and no taller than a pile gets (the facet service's
// work area, judged from the snapshot alone).
std::vector<const Facet*> TableFacets(const FacetRecord& rec) {
  std::vector<const Facet*> out;
  for (const Facet& f : rec.set.facets) {
    if (OffWorkArea(f, rec.work_area).empty()) out.push_back(&f);
  }
  return out;
}

/**
 * The object perception found no facet on (paper 001's lesson learned: the operator points
 * at it): the snapshot's points 1.5 to 30 cm above the support, over the table (the world
 * model's support hull, 1 cm in; anywhere without one), that no
 * object facet of `on_table` covers, gathered within 5 cm of the highest of them (away from
 * `avoid`). The request's target is their centroid at the highest point's height, its axis
 * their principal axis in the support plane, its width their extent across it. None when
 * fewer than min_points such points are left.
 */
std::optional<CompliantRequest> UncoveredObject(const Snapshot& snap, const FacetRecord& rec,
                                                const std::vector<const Facet*>& on_table,
                                                const perception::PerceivedSupport* table,
                                                const std::vector<Eigen::Vector3d>& avoid,
                                                double avoid_radius_m) {
  constexpr int kStride = 2, kMinPoints = 12;
  const perception::SupportSurface& support = rec.set.support;
  std::vector<bool> covered(rec.set.facets.size() + 1, false);
  for (const Facet* f : on_table) covered[f->id] = true;
  const auto& labels = rec.images.labels;
  std::vector<Eigen::Vector3d> pts;
  for (int v = 0; v < snap.depth_m.height(); v += kStride) {
    for (int u = 0; u < snap.depth_m.width(); u += kStride) {
      const float d = snap.depth_m.at(u, v);
      if (!(d > 0) || !std::isfinite(d)) continue;
      if (labels.Contains(u, v)) {
        const int k = labels.at(u, v);
        if (k > 0 && k < static_cast<int>(covered.size()) && covered[k]) continue;
      }
      const Eigen::Vector3d p = snap.X_WC * snap.intrinsics.Backproject(u, v, d);
      const double h = support.Height(p);
      if (h < 0.015 || h > 0.30) continue;
      if (table != nullptr && !table->OverHull(p, -0.01)) continue;
      bool skip = false;
      for (const auto& a : avoid) skip = skip || (a - p).head<2>().norm() < avoid_radius_m;
      if (!skip) pts.push_back(p);
    }
  }
  if (static_cast<int>(pts.size()) < kMinPoints) return std::nullopt;
  const Eigen::Vector3d n = support.n_W;
  const auto top = std::max_element(pts.begin(), pts.end(), [&](const auto& a, const auto& b) {
    return support.Height(a) < support.Height(b);
  });
  const Eigen::Vector3d seed = *top;
  std::vector<Eigen::Vector3d> blob;
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p - seed;
    if ((d - d.dot(n) * n).norm() < 0.05) blob.push_back(p);
  }
  const auto t = perception::TargetFromPoints(blob, support, kMinPoints);
  if (!t) return std::nullopt;
  CompliantRequest r;
  r.action = "grasp";
  r.target_W = t->target_W;
  r.axis_W = t->axis_W;
  r.support_n_W = n;
  r.support_d = support.d;
  r.top_height_m = t->top_height_m;
  r.grasp_width_m = t->width_m;
  r.origin = "pixel:" + snap.id + ":uncovered";
  return r;
}

// When no facet is left: an object perception missed is acted on where its points are, as the
// operator would point at it; a grasp that failed there becomes a pull, then nothing. A grasp
// drops at `drop`. None when no such object is left.
std::optional<CompliantRequest> UncoveredTarget(
    const Snapshot& snap, const FacetRecord& rec, const perception::PerceivedSupport* table,
    const std::vector<Eigen::Vector3d>& failed_grasps,
    std::map<std::string, std::vector<Eigen::Vector3d>>& failed_moves, double retry_radius_m,
    const std::optional<Eigen::Vector3d>& drop) {
  std::vector<Eigen::Vector3d> avoid = failed_moves["pull"];
  std::optional<CompliantRequest> uncovered =
      UncoveredObject(snap, rec, {}, table, avoid, retry_radius_m);
  if (!uncovered) return std::nullopt;
  for (const auto& p : failed_grasps)
    if ((p - uncovered->target_W).head<2>().norm() < retry_radius_m) uncovered->action = "pull";
  if (uncovered->action == "grasp") uncovered->drop_W = drop;
  return uncovered;
}

/** A facet to act on and the action; facet null when none offers one. */
struct Choice {
  const Facet* facet = nullptr;
  std::string action;
};

// The operator's choice of paper 001, made by rule. A grasp where the fingers find free
// space beside the facet (fewest points of other facets where they go down; then the
// highest facet, the top of the pile, then the largest); never again where a grasp
// failed: that object is pulled out of the pile toward the robot (else pushed), and
// no action is repeated where it failed before.
Choice ChooseFacet(const FacetRecord& rec, const std::vector<const Facet*>& on_table,
                   const std::vector<Eigen::Vector3d>& failed_grasps,
                   std::map<std::string, std::vector<Eigen::Vector3d>>& failed_moves,
                   double retry_radius_m) {
  const auto near = [&](const std::vector<Eigen::Vector3d>& ps, const Facet& f) {
    for (const auto& p : ps)
      if ((p - f.cog_W).norm() < retry_radius_m) return true;
    return false;
  };
  const Facet* pick = nullptr;
  std::string action;
  int best_conflicts = 0;
  for (const Facet* f : on_table) {
    if (!Offers(*f, "grasp") || near(failed_grasps, *f)) continue;
    const int c = rec.finger_conflicts[f->id - 1];
    const bool better =
        pick == nullptr || c < best_conflicts ||
        (c == best_conflicts && f->top_height_m > pick->top_height_m + 0.01) ||
        (c == best_conflicts && std::abs(f->top_height_m - pick->top_height_m) <= 0.01 &&
         f->pixel_count > pick->pixel_count);
    if (better) pick = f, action = "grasp", best_conflicts = c;
  }
  // A facet with too many conflicts is better pulled out first, when one failed before.
  for (size_t i = 0; pick == nullptr && i < on_table.size(); ++i) {
    const Facet* f = on_table[i];
    if (!near(failed_grasps, *f)) continue;
    for (const char* kind : {"pull", "push"}) {
      if (pick == nullptr && Offers(*f, kind) && !near(failed_moves[kind], *f))
        pick = f, action = kind;
    }
  }
  for (size_t i = 0; pick == nullptr && i < on_table.size(); ++i) {
    for (const char* kind : {"push", "pull"}) {
      if (pick == nullptr && Offers(*on_table[i], kind) && !near(failed_moves[kind], *on_table[i]))
        pick = on_table[i], action = kind;
    }
  }
  return {pick, action};
}

// The job acting on the uncovered object when there is one, else on the chosen facet.
JobRequest ActionJob(const FacetRecord& rec, const Choice& choice,
                     const std::optional<CompliantRequest>& uncovered,
                     const std::optional<Eigen::Vector3d>& drop) {
  JobRequest job;
  if (uncovered) {
    job.compliant = *uncovered;
  } else {
    job.compliant = RequestForFacet(rec, choice.facet->id, choice.action, drop);
    if (choice.action == "grasp") job.compliant->grasp_width_m = choice.facet->grasp_width_m;
  }
  job.facets_id = rec.id;
  job.facet = uncovered ? 0 : choice.facet->id;
  job.origin = "clearing";
  return job;
}

// An action's object, status and reason from its job (the job's state when it has no compliant
// outcome, "lost" when it is gone).
ClearingAction ActionOutcome(const std::optional<JobInfo>& done) {
  ClearingAction a;
  if (done && done->compliant_outcome) {
    a.object = done->compliant_outcome->object;
    a.status = StatusName(done->compliant_outcome->status);
    a.reason = done->compliant_outcome->reason;
    a.sim_time_s = done->compliant_outcome->sim_time_s;
  } else {
    a.status = done ? JobStateName(done->state) : "lost";
    a.reason = done ? done->message : "the job is gone";
  }
  return a;
}

}  // namespace

void ClearingParams::Validate() const {
  if (max_actions < 1 || max_actions > 200)
    throw std::invalid_argument("max_actions must be in [1, 200], not " +
                                std::to_string(max_actions));
  if (max_failures_in_row < 1) throw std::invalid_argument("max_failures_in_row must be >= 1");
  if (!(retry_radius_m >= 0)) throw std::invalid_argument("retry_radius_m must be >= 0");
  if (!(job_timeout_s > 0)) throw std::invalid_argument("job_timeout_s must be > 0");
}

ClearingTask::ClearingTask(Workstation& ws, RobotExecutor& ex, FacetService& facets,
                           Callback on_change)
    : ws_(ws), ex_(ex), facets_(facets), on_change_(std::move(on_change)) {}

ClearingTask::~ClearingTask() { Shutdown(); }

void ClearingTask::Shutdown() {
  Stop();
  if (thread_.joinable()) thread_.join();
}

ClearingState ClearingTask::Start(const ClearingParams& params) {
  params.Validate();
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (ActiveLocked())
      throw ServiceError(ErrorKind::kConflict, "", "a clearing run is in progress: stop it first",
                         "bad_state");
  }
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard<std::mutex> lock(mu_);
    const int64_t seq = state_.seq;
    state_ = ClearingState{};
    state_.state = "running";
    state_.seq = seq + 1;
    stop_ = false;
  }
  thread_ = std::thread([this, params] { Run(params); });
  return State();
}

ClearingState ClearingTask::Stop() {
  std::string job;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (state_.state != "running") return state_;
    stop_ = true;
    state_.state = "stopping";
    job = job_id_;
  }
  Publish();
  if (!job.empty()) {
    try {
      ex_.Cancel(job);
    } catch (const ServiceError&) {
      // Already over: the run notices the stop before its next step.
    }
  }
  cv_.notify_all();
  return State();
}

ClearingState ClearingTask::State() const {
  std::lock_guard<std::mutex> lock(mu_);
  return state_;
}

bool ClearingTask::Wait(double timeout_s) const {
  std::unique_lock<std::mutex> lock(mu_);
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [&] { return !ActiveLocked(); });
}

void ClearingTask::Publish() {
  ClearingState copy;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++state_.seq;
    copy = state_;
  }
  if (on_change_) on_change_(copy);
}

void ClearingTask::Finish(const std::string& state, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    state_.state = state;
    state_.message = message;
  }
  cv_.notify_all();
  TANDEM_LOG(kInfo, "clearing " << state << ": " << message);
  Publish();
}

void ClearingTask::Run(ClearingParams params) {
  const auto t0 = Clock::now();
  Publish();
  std::vector<Eigen::Vector3d> failed_grasps;
  failed_moves_.clear();
  int failures_in_row = 0;
  try {
    while (Step(params, failed_grasps, failures_in_row)) {
      std::lock_guard<std::mutex> lock(mu_);
      state_.elapsed_s = SecondsSince(t0);
    }
  } catch (const std::exception& e) {
    Finish("stopped", std::string("error: ") + e.what());
  }
  std::lock_guard<std::mutex> lock(mu_);
  state_.elapsed_s = SecondsSince(t0);
}

bool ClearingTask::ReadyForStep(const ClearingParams& params) {
  std::string why;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stop_) {
      why = "stopped by the operator";
    } else if (static_cast<int>(state_.actions.size()) >= params.max_actions) {
      why = "max_actions (" + std::to_string(params.max_actions) + ") reached";
    } else if (!ActiveLocked()) {
      return false;
    }
  }
  if (!why.empty()) {
    Finish("stopped", why);  // published: the page's badge follows at once
    return false;
  }
  if (!ex_.WaitIdle(params.job_timeout_s)) {
    Finish("stopped", "the robot stayed busy with other jobs");
    return false;
  }
  return true;
}

std::optional<JobInfo> ClearingTask::SubmitAndWait(const JobRequest& job, double timeout_s,
                                                   std::string& job_id) {
  const JobInfo submitted = ex_.Submit(job);
  job_id = submitted.id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_id_ = submitted.id;
  }
  ex_.WaitIdle(timeout_s);
  return ex_.Find(submitted.id);
}

bool ClearingTask::Record(const ClearingParams& params, ClearingAction a,
                          const Eigen::Vector3d& acted_at,
                          std::vector<Eigen::Vector3d>& failed_grasps, int& failures_in_row) {
  if (a.status == "success") {
    failures_in_row = 0;
  } else {
    ++failures_in_row;
    if (a.action == "grasp")
      failed_grasps.push_back(acted_at);
    else
      failed_moves_[a.action].push_back(acted_at);
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_id_.clear();
    a.n = static_cast<int>(state_.actions.size()) + 1;
    state_.actions.push_back(a);
  }
  Publish();
  if (failures_in_row >= params.max_failures_in_row) {
    Finish("stopped", std::to_string(failures_in_row) + " actions failed in a row");
    return false;
  }
  return true;
}

bool ClearingTask::Step(const ClearingParams& params, std::vector<Eigen::Vector3d>& failed_grasps,
                        int& failures_in_row) {
  if (!ReadyForStep(params)) return false;
  const auto t0 = Clock::now();
  const auto snap = ws_.TakeSnapshot(params.noise, std::nullopt);
  const auto rec = facets_.Detect(snap->id);
  const double perception_ms = 1e3 * SecondsSince(t0);
  const std::vector<const Facet*> on_table = TableFacets(*rec);
  {
    std::lock_guard<std::mutex> lock(mu_);
    state_.facets_id = rec->id;
    state_.snapshot_id = snap->id;
    state_.remaining_facets = static_cast<int>(on_table.size());
  }
  Publish();  // the page shows the snapshot and its facets while the robot acts
  const std::optional<Eigen::Vector3d> drop = BinDropPoint(ws_.scene());
  std::optional<CompliantRequest> uncovered;
  if (on_table.empty()) {
    // The table as the robot perceived it: the largest support above the floor.
    const Workstation::PerceivedWorld seen = ws_.Perceived();
    const perception::PerceivedSupport* table = nullptr;
    for (const auto& sup : seen.supports) {
      if (sup.height_m > 0.1 && (!table || sup.inliers > table->inliers)) table = &sup;
    }
    uncovered = UncoveredTarget(*snap, *rec, table, failed_grasps, failed_moves_,
                                params.retry_radius_m, drop);
    if (!uncovered) {
      Finish("done", "no facets remain on the table");
      return false;
    }
  }
  const Choice choice =
      ChooseFacet(*rec, on_table, failed_grasps, failed_moves_, params.retry_radius_m);
  if (choice.facet == nullptr && !uncovered) {
    Finish("stopped", std::to_string(on_table.size()) +
                          " facets remain and none offers an action (see their reasons)");
    return false;
  }
  const std::string action = uncovered ? uncovered->action : choice.action;
  JobRequest job = ActionJob(*rec, choice, uncovered, drop);
  {
    // The clearing's actions plan on an empty world for now (the robot's own placement only):
    // on the world model of the moment, the launch poses of 3 to 6 of the pile test's first 16
    // actions find no collision-free IK, depending on which snapshots it integrated
    // (tests/app/compliant_runner_test.cc, ClearingRunPutsMostOfThePileIntoTheBin); the
    // guarded move finds the pile and the table by force. To do: plan on the world model.
    auto world = std::make_shared<task::PlanningWorld>();
    world->scene.robot = ws_.scene().robot;
    job.planning = std::move(world);
  }
  const Eigen::Vector3d acted_at = uncovered ? uncovered->target_W : choice.facet->cog_W;
  std::string job_id;
  const std::optional<JobInfo> done = SubmitAndWait(job, params.job_timeout_s, job_id);
  const double time_s = SecondsSince(t0);
  ClearingAction a = ActionOutcome(done);
  a.facets_id = rec->id;
  a.facet = job.facet;
  a.facets_on_table = static_cast<int>(on_table.size());
  a.action = action;
  a.job_id = job_id;
  a.time_s = time_s;
  a.perception_ms = perception_ms;
  return Record(params, a, acted_at, failed_grasps, failures_in_row);
}

}  // namespace tandem::app

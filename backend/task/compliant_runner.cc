// PickRunner::RunCompliant: paper 001's compliant grasp, push and pull (section 5) in physics.
// A planned motion brings the open hand to a launch pose above the target; from there the
// tool frame is servoed once per control tick by damped least squares on the arm's Jacobian
// (velocity-based operational-space control, the paper's [10]) with the wrist force along the
// palm normal as feedback; the outcome is judged by physics.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/log.h"
#include "scene/kinematics.h"
#include "task/internal_compliant_run.h"
#include "task/internal_pick_runner.h"
#include "task/pick_runner.h"

namespace tandem::task {
namespace {

using internal::Clock;
using internal::Num;
using planning::ContactMode;
using planning::PickStage;

/** The first bad field of a request, as "field: why"; empty when it is fine. */
std::string Invalid(const CompliantRequest& r) {
  if (r.action != "grasp" && r.action != "push" && r.action != "pull") {
    return "action: '" + r.action + "' is not one of grasp, push, pull";
  }
  if (!r.target_W.allFinite()) return "target_W: the point must have finite coordinates";
  if (!r.axis_W.allFinite()) return "axis_W: the axis must have finite coordinates";
  const double n = r.support_n_W.norm();
  if (!r.support_n_W.allFinite() || std::abs(n - 1) > 1e-3 || !(r.support_n_W.z() > 0.5)) {
    return "support_n_W: must be a unit vector pointing up (z > 0.5), got norm " + Num(n);
  }
  if (!std::isfinite(r.support_d)) return "support_d: must be a finite number";
  if (!(r.top_height_m >= 0 && r.top_height_m <= 0.4)) {
    return "top_height_m = " + Num(r.top_height_m) + " must be in [0, 0.4] m";
  }
  if (!(r.grasp_width_m >= 0 && r.grasp_width_m <= 0.3)) {
    return "grasp_width_m = " + Num(r.grasp_width_m) + " must be in [0, 0.3] m (0 = unknown)";
  }
  if (r.action != "grasp" && !(r.push_distance_m > 0 && r.push_distance_m <= 0.4)) {
    return "push_distance_m = " + Num(r.push_distance_m) + " must be in (0, 0.4] m";
  }
  if (r.drop_W && !r.drop_W->allFinite()) return "drop_W: the point must have finite coordinates";
  return "";
}

}  // namespace

namespace internal {

void CompliantRun::Run() {
  // The judge's record of where things were, to name what the action acted on.
  const int n = m_.judge->object_count();
  p_WO0_ = m_.judge->ObjectPositions();
  const auto& p_WO0 = p_WO0_;
  bool ok = r_.action == "grasp" ? Grasp() : Push(r_.action == "push");
  if (m_.cancel.cancelled()) {
    out_.status = CompliantStatus::kCancelled;
    ended_ = true;
    out_.reason = "cancelled during " + (phase_ ? out_.phases[*phase_].name : std::string("?"));
    if (phase_) Finish(PhaseStatus::kCancelled, "cancelled");
    ok = false;
  }
  // The object acted on: the held one, else the one that moved most.
  const auto p_WO1 = m_.judge->ObjectPositions();
  int most = -1;
  double moved = 0;
  for (int i = 0; i < n; ++i) {
    const double d = (p_WO1[i] - p_WO0[i]).norm();
    if (d > moved) moved = d, most = i;
  }
  if (held_ < 0 && most >= 0 && moved > 0.005) held_ = most;
  if (held_ >= 0) {
    out_.object = m_.judge->ObjectName(held_);
    out_.object_moved_m = (p_WO1[held_] - p_WO0[held_]).norm();
  }
  if (!ended_) {
    ended_ = true;
    out_.status = ok ? CompliantStatus::kSuccess : CompliantStatus::kFailed;
    // A failure without a cause is a defect: the operator still learns how far it got.
    if (!ok) {
      out_.reason =
          "the action ended without a status after its " +
          (out_.phases.empty() ? std::string("start") : out_.phases.back().name + " phase");
    }
  }
}

void CompliantRun::Preview(PickPreview& pv) {
  const auto t0 = Clock::now();
  Eigen::Isometry3d X_launch;
  double finger_m = 0;
  std::vector<Eigen::Vector3d> stroke;
  const double tip_on_support = cp_.tool_tip_offset_m - r_.support_d;  // n . p at the support
  if (r_.action == "grasp") {
    Eigen::Vector3d axis, close_dir;
    double opening = 0;
    GraspShape(axis, close_dir, opening);
    X_launch = GraspLaunch(p_s_, close_dir);
    finger_m = 0.5 * opening;
    const Eigen::Vector3d p = X_launch.translation();
    stroke = {p, p - (n_.dot(p) - tip_on_support) * n_};
  } else {
    Eigen::Vector3d u;
    X_launch = PushLaunch(r_.action == "push", u);
    finger_m = 0.5 * cp_.push_opening_m;
    const Eigen::Vector3d p = X_launch.translation();
    const Eigen::Vector3d down = p - (n_.dot(p) - tip_on_support - cp_.push_backoff_m) * n_;
    stroke = {p, down, down + r_.push_distance_m * u};
  }
  m_.target = -1;
  m_.ApplyMode(ContactMode::kFree);
  std::vector<double> q = m_.Now();
  q[m_.finger_q] = std::min(m_.finger_upper, finger_m);
  const auto plan = m_.planner->PlanToPose(PickStage::kPregrasp, q, X_launch, ContactMode::kFree,
                                           m_.Validity(), m_.cancel);
  pv.plan_s = SecondsSince(t0);
  pv.grasp_kind = r_.action;
  pv.X_WG = X_launch;
  pv.q_pregrasp = q;
  if (m_.cancel.cancelled()) {
    pv.status = PickStatus::kCancelled;
    return;
  }
  if (!plan.ok()) {
    pv.status = PickStatus::kUnreachable;
    pv.reason =
        "launch: " + std::string(planning::StagePlanStatusName(plan.status)) + ": " + plan.reason;
    return;
  }
  const auto add = [&pv](const Eigen::Vector3d& p) {
    if (pv.tool_path_W.empty() || (p - pv.tool_path_W.back()).norm() >= 0.02) {
      pv.tool_path_W.push_back(p);
    }
  };
  const double duration = plan.trajectory.duration_s();
  std::vector<double> q_full = q;
  for (double t = 0;; t = std::min(duration, t + 0.02)) {
    m_.planner->space().Insert(plan.trajectory.Sample(t).q, q_full);
    add(m_.planner->ToolPose(q_full).translation());
    if (t >= duration) break;
  }
  pv.q_grasp = q_full;
  for (size_t i = 1; i < stroke.size(); ++i) {
    const double len = (stroke[i] - stroke[i - 1]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.02)));
    for (int k = 1; k <= n; ++k) add(stroke[i - 1] + (stroke[i] - stroke[i - 1]) * k / n);
  }
  pv.status = PickStatus::kPlanned;
}

}  // namespace internal

void PickRunner::Impl::ForgetTarget(const Eigen::Vector3d& p_s, const Eigen::Vector3d& n,
                                    double top_m, double radius_m) {
  const size_t before = planning.voxels_W.size();
  std::erase_if(planning.voxels_W, [&](const Eigen::Vector3d& v) {
    const Eigen::Vector3d d = v - p_s;
    const double h = n.dot(d);
    return (d - h * n).norm() <= radius_m && h >= -planning.voxel_m && h <= top_m + 0.02;
  });
  if (planning.voxels_W.size() != before) {
    checker->SetOccupancy(planning.voxels_W, planning.voxel_m);
  }
}

CompliantOutcome PickRunner::RunCompliant(
    const CompliantRequest& request, const CancelToken& cancel,
    const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  CompliantOutcome out;
  out.action = request.action;
  if (const std::string why = Invalid(request); !why.empty()) {
    out.status = CompliantStatus::kInvalidRequest;
    out.reason = why;
    return out;
  }
  m.BeginAction(cancel, progress);
  Settle();
  m.touching.clear();
  const double sim0 = m.io->time_s();
  internal::CompliantRun run(m, request, out);
  run.Run();
  if (m.attached) m.ApplyMode(ContactMode::kFree);
  m.target = -1;
  m.recovering = false;
  m.activity.clear();
  out.sim_time_s = m.io->time_s() - sim0;
  out.wall_s = SecondsSince(t0);
  return out;
}

PickPreview PickRunner::PreviewCompliant(const CompliantRequest& request,
                                         const CancelToken& cancel) {
  Impl& m = *impl_;
  PickPreview pv;
  pv.grasp_kind = request.action;
  if (const std::string why = Invalid(request); !why.empty()) {
    pv.status = PickStatus::kInvalidRequest;
    pv.reason = why;
    return pv;
  }
  m.BeginAction(cancel, nullptr);
  Settle();
  CompliantOutcome unused;
  internal::CompliantRun run(m, request, unused);
  run.Preview(pv);
  m.target = -1;
  return pv;
}

}  // namespace tandem::task

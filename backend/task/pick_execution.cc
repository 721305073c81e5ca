// PickRunner::Impl's motion primitives: contact modes of the collision checker, control ticks,
// following a trajectory, executing a stage plan and moving the gripper.
#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "task/internal_pick_runner.h"

namespace tandem::task {

using internal::Clock;
using internal::PickStatusOf;
using internal::StageStatusOf;
using planning::ContactMode;

void PickRunner::Impl::ApplyMode(ContactMode m, const Eigen::Isometry3d& X_PO) {
  const int t = PlanTarget();
  if (t < 0) {  // a drive to an explicit pose: no object the hand may touch
    mode = m;
    return;
  }
  const bool touch = m != ContactMode::kFree;
  for (const auto& link : p.gripper_links) checker->SetContactAllowed(t, link, touch);
  if (m == ContactMode::kCarrying && !attached) {
    checker->AttachObject(t, p.carry_link, X_PO);
    attached = true;
  } else if (m != ContactMode::kCarrying && attached) {
    checker->DetachObject(t);
    attached = false;
  }
  mode = m;
}

planning::StageValidityFn PickRunner::Impl::Validity() {
  return [this](const std::vector<double>& q, ContactMode m, double padding_m) {
    // Carrying needs the object's pose in the hand, so it is set up before planning starts;
    // the other modes are switched here.
    if (m != mode && m != ContactMode::kCarrying) ApplyMode(m);
    return !checker->InCollision(q, padding_m);
  };
}

void PickRunner::Impl::RecordContacts() {
  std::set<std::pair<std::string, std::string>> now;
  const std::string* target_name = target >= 0 ? &judge->ObjectName(target) : nullptr;
  for (const auto& c : judge->RobotContacts()) {
    if (target_name && c.body == *target_name) continue;
    std::pair<std::string, std::string> key{c.link, c.body};
    if (baseline_contacts.count(key)) continue;
    if (!touching.count(key) && contacts) {
      contacts->push_back({c.link, c.body, Label(), io->time_s()});
    }
    now.insert(std::move(key));
  }
  touching = std::move(now);
}

bool PickRunner::Impl::Tick(const std::vector<double>& q_cmd) {
  if (cancel.cancelled()) {
    // Freeze: the arm is commanded to stay where it is at this tick.
    io->SetJointTargets(io->joint_positions());
    return false;
  }
  io->SetJointTargets(q_cmd);
  io->Step(p.tick_s);
  RecordContacts();
  return true;
}

bool PickRunner::Impl::Follow(const planning::JointSpace& space,
                              const planning::Trajectory& trajectory) {
  const double duration = trajectory.duration_s();
  std::vector<double> q = Now();
  for (double t = p.tick_s; t < duration + p.hold_s + 0.5 * p.tick_s; t += p.tick_s) {
    space.Insert(trajectory.Sample(std::min(t, duration)).q, q);
    if (!Tick(q)) return false;
    if (progress) {
      progress(
          {stage, std::min(1.0, t / std::max(duration, 1e-9)), io->time_s(), Label(), recovering});
    }
  }
  return true;
}

bool PickRunner::Impl::Execute(const planning::StagePlan& plan) {
  StageOutcome& so = Stage(plan.stage);
  stage = plan.stage;
  so.method = plan.method;
  so.plan_s = plan.ik_time_s + plan.plan_time_s;
  so.waypoints = static_cast<int>(plan.path.size());
  const auto t0 = Clock::now();
  const double sim0 = io->time_s();
  if (!Follow(planner->space(), plan.trajectory)) {
    so.status = StageStatus::kCancelled;
    so.reason = "cancelled during the motion";
    so.execute_s = io->time_s() - sim0;
    so.wall_s = SecondsSince(t0);
    return false;
  }
  so.status = StageStatus::kDone;
  so.execute_s = io->time_s() - sim0;
  so.wall_s = SecondsSince(t0);
  if (target >= 0) so.object_p_W = judge->ObjectPositions()[target];
  return true;
}

bool PickRunner::Impl::MoveGripper(double finger_m) {
  const auto t0 = Clock::now();
  const double sim0 = io->time_s();
  StageOutcome& so = Stage(stage);
  if (so.method.empty()) so.method = "gripper";
  io->SetGripperTarget(finger_m);
  const std::vector<double> q = Now();
  double last = io->joint_positions()[finger_q];
  int still = 0;
  // Done when the fingers reach the command or stop (the force limit) for a few ticks.
  while (io->time_s() - sim0 < p.gripper_timeout_s && still < 6) {
    if (!Tick(q)) {
      so.status = StageStatus::kCancelled;
      so.reason = "cancelled while the gripper moved";
      return false;
    }
    const double f = io->joint_positions()[finger_q];
    still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
    last = f;
    if (progress)
      progress(
          {stage, (io->time_s() - sim0) / p.gripper_timeout_s, io->time_s(), Label(), recovering});
  }
  so.status = StageStatus::kDone;
  so.execute_s += io->time_s() - sim0;  // adds to a motion's time when it waits after one
  so.wall_s += SecondsSince(t0);
  if (target >= 0) so.object_p_W = judge->ObjectPositions()[target];
  return true;
}

bool PickRunner::Impl::PlanFailed(const planning::StagePlan& plan) {
  if (plan.ok()) return false;
  StageOutcome& so = Stage(plan.stage);
  so.status = StageStatusOf(plan.status);
  so.reason = plan.reason;
  so.method = plan.method;
  so.plan_s = plan.ik_time_s + plan.plan_time_s;
  if (!plan.q_blocked.empty()) {
    // Name what the straight motion ran into.
    ApplyMode(plan.mode == ContactMode::kCarrying ? mode : plan.mode);
    sim::CollisionReport report;
    checker->InCollision(plan.q_blocked, p.plan.linear_padding_m, &report);
    for (const auto& pair : report.pairs) so.reason += " [" + pair.a + " - " + pair.b + "]";
  }
  out->status = PickStatusOf(plan.status);
  out->reason = std::string(PickStageName(plan.stage)) + ": " + so.reason;
  return true;
}

}  // namespace tandem::task

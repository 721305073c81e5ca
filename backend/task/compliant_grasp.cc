// CompliantRun's grasp (paper 001, 5.1): the hand's shape and launch pose, the guarded move
// down to contact, closing with force control, the lift and its check, transport and drop.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/log.h"
#include "task/internal_compliant_run.h"

namespace tandem::task::internal {

using planning::ContactMode;
using planning::PickStage;

bool CompliantRun::GuardedMove() {
  Begin("guarded_move");
  X_d_ = Tool();
  X_d_.linear() = R_d_;
  const double h0 = TipHeight(Tool());
  const double travel = h0 + cp_.depth_limit_m;
  double force = 0;
  while (true) {
    if (!ServoTick(-cp_.approach_speed_mps * n_))
      return Fail(CompliantStatus::kCancelled, "cancelled");
    force = NormalForce();
    const double h = TipHeight(Tool());
    Progress((h0 - h) / std::max(travel, 1e-9));
    if (force >= cp_.contact_force_N) break;
    if (h < -cp_.depth_limit_m) {
      return Fail(CompliantStatus::kNoContact,
                  "no contact force above " + Num(cp_.contact_force_N) + " N down to " +
                      Num(100 * cp_.depth_limit_m) + " cm below the support");
    }
  }
  // Stop where contact was made: the desired pose goes back to where the tool is.
  X_d_.translation() = Tool().translation();
  out_.contact_force_N = force;
  out_.contact_height_m = TipHeight(Tool());
  return Finish(PhaseStatus::kDone, "stopped on " + Touching());
}

bool CompliantRun::Close() {
  Begin("close");
  m_.io->SetGripperTarget(0.0);
  const double h_floor = out_.contact_height_m - cp_.close_max_descent_m;
  double last = m_.Now()[m_.finger_q];
  int still = 0;
  const double t0 = m_.io->time_s();
  while (m_.io->time_s() - t0 < cp_.gripper_timeout_s && still < 8) {
    double v = Comply(NormalForce(), cp_.force_setpoint_N);
    if (TipHeight(X_d_) <= h_floor) v = std::max(v, 0.0);
    if (!ServoTick(v * n_)) return Fail(CompliantStatus::kCancelled, "cancelled");
    const double f = m_.Now()[m_.finger_q];
    still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
    last = f;
    Progress(1 - f / std::max(m_.finger_upper, 1e-9));
  }
  return Finish(PhaseStatus::kDone);
}

bool CompliantRun::Lift() {
  Begin("lift");
  std::string error;
  if (!MoveTo(Tool().translation() + cp_.lift_m * n_, cp_.lift_speed_mps, &error)) {
    return m_.cancel.cancelled() ? Fail(CompliantStatus::kCancelled, "cancelled")
                                 : Fail(CompliantStatus::kGraspFailed, error);
  }
  for (int k = 0; k < 10; ++k) {
    if (!Hold()) return Fail(CompliantStatus::kCancelled, "cancelled");
  }
  // The judge's: which object left the table in the hand (the outcome's, never the robot's).
  for (int i = 0; i < m_.judge->object_count(); ++i) {
    if (m_.judge->ObjectLifted(i, m_.p.lift_success_m)) {
      held_ = i;
      break;
    }
  }
  out_.lifted = held_ >= 0;
  // The robot's own check, as a pick's: the fingers stopped short of closing, or the wrist
  // carries a load.
  if (!m_.Holding()) {
    return Fail(CompliantStatus::kGraspFailed,
                "the fingers closed to " + Num(2e3 * m_.Now()[m_.finger_q]) + " mm and the " +
                    "wrist carries " + Num(m_.io->WristWrench().force_N.norm()) +
                    " N after the lift: nothing in the hand");
  }
  return Finish(PhaseStatus::kDone);
}

bool CompliantRun::Transport() {
  Begin("transport");
  const Eigen::Vector3d goal = *r_.drop_W;
  Eigen::Vector3d p = Tool().translation();
  const double z = std::max(p.z(), goal.z());
  std::string error, how;
  for (const Eigen::Vector3d& via :
       {Eigen::Vector3d(p.x(), p.y(), z), Eigen::Vector3d(goal.x(), goal.y(), z), goal}) {
    if (MoveTo(via, cp_.transport_speed_mps, &error)) continue;
    if (m_.cancel.cancelled()) return Fail(CompliantStatus::kCancelled, "cancelled");
    if (!PlannedTo(goal, error)) return Fail(CompliantStatus::kUnreachable, error);
    how = "planned: " + error;
    break;
  }
  if (!m_.Holding()) {
    return Fail(CompliantStatus::kGraspFailed,
                "the object slipped out of the hand during the transport (the fingers closed)");
  }
  return Finish(PhaseStatus::kDone, how);
}

bool CompliantRun::PlannedTo(const Eigen::Vector3d& p_goal, std::string& error) {
  const auto t0 = Clock::now();
  m_.target = held_;
  m_.ApplyMode(ContactMode::kFree);
  ContactMode mode = ContactMode::kFree;
  if (m_.checker->InCollision(m_.Now(), m_.p.plan.linear_padding_m)) {
    mode = ContactMode::kTouchTarget;
  }
  Eigen::Isometry3d X_goal = Eigen::Isometry3d::Identity();
  X_goal.linear() = R_d_;
  X_goal.translation() = p_goal;
  const auto plan =
      m_.planner->PlanToPose(PickStage::kCarry, m_.Now(), X_goal, mode, Validity(), m_.cancel);
  out_.plan_s += SecondsSince(t0);
  m_.target = -1;
  if (!plan.ok()) {
    error += "; no plan either: " + std::string(planning::StagePlanStatusName(plan.status)) + ": " +
             plan.reason;
    return false;
  }
  if (!m_.Follow(m_.planner->space(), plan.trajectory)) return false;
  X_d_ = Tool();
  X_d_.linear() = R_d_;
  return true;
}

bool CompliantRun::Drop() {
  Begin("drop");
  if (!MoveFingers(m_.finger_upper)) return Fail(CompliantStatus::kCancelled, "cancelled");
  for (double t = 0; t < cp_.drop_wait_s; t += m_.p.tick_s) {
    if (!Hold()) return Fail(CompliantStatus::kCancelled, "cancelled");
  }
  // The judge's: where the object landed.
  if (held_ < 0) {
    return Fail(CompliantStatus::kGraspFailed,
                "judge: the hand held something, but no object left the table with it");
  }
  if (!m_.judge->has_bin()) {
    return Finish(PhaseStatus::kDone, "no bin in the scene: dropped at drop_W");
  }
  out_.in_bin = m_.judge->InBin(held_);
  if (!out_.in_bin) {
    const Eigen::Vector3d p_WO = m_.judge->ObjectPositions()[held_];
    return Fail(CompliantStatus::kGraspFailed, "the object landed outside the bin, at (" +
                                                   Num(p_WO.x()) + ", " + Num(p_WO.y()) + ", " +
                                                   Num(p_WO.z()) + ") m");
  }
  return Finish(PhaseStatus::kDone);
}

bool CompliantRun::Straddle(const Eigen::Vector3d& close_dir, double& opening) {
  const double high = std::max(cp_.straddle_min_m, cp_.straddle_fraction * r_.top_height_m);
  const double widest = 2 * m_.finger_upper;
  for (int attempt = 0;; ++attempt) {
    if (!GuardedMove()) return false;
    if (out_.contact_height_m <= high || attempt >= cp_.regrasp_attempts) return true;
    const double left = m_.io->left_finger_force_N();
    const double right = m_.io->right_finger_force_N();
    const bool left_on = left > 0.5 && left >= 0.3 * right;
    const bool right_on = right > 0.5 && right >= 0.3 * left;
    // Left finger on the +close_dir side (G's y axis).
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    double next = opening;
    std::string what;
    if (left_on != right_on && opening >= widest - 1e-3) {
      // Fully open (width unknown, or the sized opening already widened): a finger on
      // the object itself, off centre by the perception error; the hand goes toward it.
      shift = (left_on ? 1.0 : -1.0) * cp_.regrasp_step_m * close_dir;
      what = "hand moved " + Num(100 * cp_.regrasp_step_m) + " cm toward the " +
             (left_on ? "left" : "right") + " finger";
    } else if (left_on != right_on) {
      next = std::max(cp_.min_grasp_opening_m, opening - cp_.regrasp_step_m);
      shift = (left_on ? -0.5 : 0.5) * (opening - next) * close_dir;
      what = std::string(left_on ? "left" : "right") + " finger moved in " +
             Num(100 * (opening - next)) + " cm";
    } else if (opening < widest - 1e-3) {
      next = widest;
      what = "opened fully";
    } else {
      return true;  // nothing left to try: close where the hand is
    }
    Begin("regrasp");
    const std::string why = "the fingertips stopped " + Num(100 * out_.contact_height_m) +
                            " cm above the support on " + Touching() + "; " + what;
    std::string error;
    const Eigen::Vector3d up =
        Tool().translation() + (cp_.launch_clearance_m * 0.5 + 0.01) * n_ + shift;
    if (!MoveTo(up, cp_.approach_speed_mps * 2, &error)) {
      return m_.cancel.cancelled() ? Fail(CompliantStatus::kCancelled, "cancelled")
                                   : Fail(CompliantStatus::kUnreachable, error);
    }
    opening = next;
    if (!MoveFingers(0.5 * opening)) return Fail(CompliantStatus::kCancelled, "cancelled");
    Finish(PhaseStatus::kDone, why);
  }
}

void CompliantRun::GraspShape(Eigen::Vector3d& axis, Eigen::Vector3d& close_dir,
                              double& opening) const {
  // Fingers close across the principal axis: G's z along it, y (closing) across it.
  axis = InPlane(r_.axis_W);
  if (axis.squaredNorm() < 1e-12) axis = n_.cross(away_);
  axis.normalize();
  close_dir = axis.cross(-n_);
  if (close_dir.dot(away_) < 0) close_dir = -close_dir;  // one of the two, deterministically
  opening = 2 * m_.finger_upper;
  if (r_.grasp_width_m > 0) {
    opening = std::clamp(r_.grasp_width_m + 2 * cp_.grasp_margin_m,
                         std::min(cp_.min_grasp_opening_m, opening), opening);
  }
}

bool CompliantRun::Grasp() {
  Eigen::Vector3d axis, close_dir;
  double opening = 0;
  GraspShape(axis, close_dir, opening);
  // The hand may touch what it acts on: the target's voxels are not obstacles.
  m_.ForgetTarget(p_s_, n_, r_.top_height_m, 0.5 * opening + cp_.grasp_margin_m);
  if (!Launch(GraspLaunch(p_s_, close_dir), 0.5 * opening)) return false;
  bool ok = Straddle(close_dir, opening);
  TANDEM_LOG(kDebug, "guarded: h " << out_.contact_height_m << " " << Touching());
  ok = ok && Close();
  TANDEM_LOG(kDebug, "closed: finger " << m_.Now()[m_.finger_q] << " tip h " << TipHeight(Tool())
                                       << " " << Touching());
  ok = ok && Lift();
  if (ok && r_.drop_W) ok = Transport() && Drop();
  if (m_.cancel.cancelled()) return false;
  if (!ok) {
    // Let go of whatever the fingers hold and clear the scene before going home: recovery
    // moves of a failed action (the job stays failed at the phase that failed).
    m_.recovering = true;
    Begin("release");
    if (!MoveFingers(m_.finger_upper)) return false;
    Finish(PhaseStatus::kDone);
  }
  // Up and home; a retreat cut short (the arm at the edge of its reach over the bin) leaves
  // the action's outcome as it is: home plans from wherever the arm stopped.
  if (!ok || r_.drop_W) {
    Retreat();
    if (m_.cancel.cancelled()) return false;
    Home();
  }
  return ok;
}

}  // namespace tandem::task::internal

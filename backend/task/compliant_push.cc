// CompliantRun's push and pull (paper 001, 5.2): the launch pose behind (or beyond) the
// target, down to the support, then a stroke along it that keeps contact.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "task/internal_compliant_run.h"

namespace tandem::task::internal {

Eigen::Isometry3d CompliantRun::PushLaunch(bool push, Eigen::Vector3d& u) const {
  u = push ? away_ : Eigen::Vector3d(-away_);
  Eigen::Isometry3d X_launch = Eigen::Isometry3d::Identity();
  X_launch.linear() = HandRotation(n_.cross(u));
  X_launch.translation() = p_s_ - cp_.push_standoff_m * u +
                           (r_.top_height_m + cp_.launch_clearance_m + cp_.tool_tip_offset_m) * n_;
  return X_launch;
}

bool CompliantRun::Push(bool push) {
  Eigen::Vector3d u;
  const Eigen::Isometry3d X_launch = PushLaunch(push, u);
  // The hand may touch what it acts on: the target's voxels are not obstacles.
  m_.ForgetTarget(p_s_, n_, r_.top_height_m, cp_.push_standoff_m + 0.02);
  if (!Launch(X_launch, 0.5 * cp_.push_opening_m)) return false;
  bool ok = false;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (!GuardedMove()) break;
    if (out_.contact_height_m < 0.015) {
      ok = true;
      break;
    }
    // The fingertips landed on the object: up, and further back along the motion.
    Begin("launch");
    std::string error;
    const Eigen::Vector3d back = Tool().translation() + 0.03 * n_ - 0.025 * u;
    if (!MoveTo(back, cp_.approach_speed_mps, &error)) {
      Fail(m_.cancel.cancelled() ? CompliantStatus::kCancelled : CompliantStatus::kUnreachable,
           error);
      break;
    }
    Finish(PhaseStatus::kDone, "the fingertips landed on the object; moved back 2.5 cm");
  }
  if (m_.cancel.cancelled()) return false;
  if (ok) ok = PushAlong(u);
  if (m_.cancel.cancelled()) return false;
  m_.recovering = !ok;
  if (!Retreat()) return false;
  Home();
  if (!ok) return false;
  // Judged in Run: an object moved at least moved_success_m.
  const auto p_WO = m_.judge->ObjectPositions();
  double most = 0;
  for (size_t i = 0; i < p_WO.size(); ++i) most = std::max(most, (p_WO[i] - p_WO0_[i]).norm());
  if (most < cp_.moved_success_m) {
    out_.status = CompliantStatus::kNothingMoved;
    ended_ = true;
    out_.reason = "push: no object moved " + Num(100 * cp_.moved_success_m) +
                  " cm or more (most: " + Num(100 * most) + " cm)";
    return false;
  }
  return true;
}

bool CompliantRun::PushAlong(const Eigen::Vector3d& u) {
  Begin("push");
  std::string error;
  if (!MoveTo(Tool().translation() + cp_.push_backoff_m * n_, cp_.approach_speed_mps, &error)) {
    return m_.cancel.cancelled() ? Fail(CompliantStatus::kCancelled, "cancelled")
                                 : Fail(CompliantStatus::kUnreachable, error);
  }
  X_d_ = Tool();
  X_d_.linear() = R_d_;
  const double h_nominal = TipHeight(X_d_);
  double s = 0, t = 0;
  const double length = r_.push_distance_m;
  while (s < length) {
    t += m_.p.tick_s;
    const double v = std::min({cp_.push_speed_mps, cp_.accel_mps2 * t,
                               std::sqrt(2 * cp_.accel_mps2 * (length - s)) + 1e-3});
    const double ds = std::min(v * m_.p.tick_s, length - s);
    s += ds;
    // Up when the fingertips press (the hand not quite parallel to the support, or on an
    // object's edge), back down to the nominal height when free.
    const double f = NormalForce();
    double vn = f > 0.5 ? Comply(f, 0.5) : -0.5 * (TipHeight(X_d_) - h_nominal) / 0.2;
    vn = std::clamp(vn, -cp_.max_servo_speed_mps, cp_.max_servo_speed_mps);
    if (!ServoTick(u * (ds / m_.p.tick_s) + vn * n_))
      return Fail(CompliantStatus::kCancelled, "cancelled");
    Progress(s / length);
  }
  return Finish(PhaseStatus::kDone);
}

}  // namespace tandem::task::internal

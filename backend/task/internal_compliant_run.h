#pragma once
/**
 * @file One compliant action in progress on a PickRunner's world (paper 001, section 5): the
 * class shared by compliant_runner.cc (the action and its preview), compliant_motion.cc (the
 * servo, planned motions), compliant_grasp.cc (the grasp's phases) and compliant_push.cc
 * (push and pull). Private to tandem_task.
 */

#include <Eigen/Dense>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "scene/kinematics.h"
#include "task/internal_pick_runner.h"
#include "task/pick_runner.h"

namespace tandem::task::internal {

/** One compliant action in progress on a PickRunner's world. */
class CompliantRun {
 public:
  CompliantRun(PickRunner::Impl& m, const CompliantRequest& r, CompliantOutcome& out)
      : m_(m), r_(r), cp_(m.p.compliant), out_(out), n_(r.support_n_W.normalized()) {
    const Eigen::Vector3d p_B = m.placement.X_WB.translation();
    p_s_ = r.target_W - (n_.dot(r.target_W) + r.support_d) * n_;
    away_ = InPlane(p_s_ - p_B);
    if (away_.squaredNorm() < 1e-12) away_ = InPlane(Eigen::Vector3d::UnitX());
    away_.normalize();
  }

  void Run();

 private:
  // ---- geometry ----
  Eigen::Vector3d InPlane(const Eigen::Vector3d& v) const { return v - v.dot(n_) * n_; }
  /** Palm along -n, fingers closing along `close_dir` (in the plane). */
  Eigen::Matrix3d HandRotation(const Eigen::Vector3d& close_dir) const {
    Eigen::Matrix3d R;
    R.col(0) = -n_;
    R.col(1) = InPlane(close_dir).normalized();
    R.col(2) = R.col(0).cross(R.col(1));
    return R;
  }
  /** Fingertips' height above the support plane at tool pose X. */
  double TipHeight(const Eigen::Isometry3d& X) const {
    return n_.dot(X.translation()) + r_.support_d - cp_.tool_tip_offset_m;
  }
  Eigen::Isometry3d Tool() const { return m_.planner->ToolPose(m_.Now()); }
  /** Wrist force along n on the hand (the support or an object pushing it up), N. */
  double NormalForce() const {
    const auto X_WF =
        scene::LinkPose(*m_.robot, m_.Now(), m_.p.sim.wrist_ft_link, m_.placement.X_WB);
    return n_.dot(X_WF.linear() * m_.io->WristWrench().force_N);
  }

  /** The robot's contacts now, as "link-body 2.1 N, ..." ("nothing" when none). */
  std::string Touching() const;

  // ---- phases ----
  void Begin(const std::string& name);
  bool Finish(PhaseStatus status, const std::string& reason = "") {
    CompliantPhase& ph = out_.phases[*phase_];
    ph.status = status;
    ph.reason = reason;
    ph.sim_time_s = m_.io->time_s() - phase_t0_;
    return status == PhaseStatus::kDone;
  }
  /** Ends the phase failed; the first failure is the action's status. */
  bool Fail(CompliantStatus status, const std::string& reason) {
    Finish(status == CompliantStatus::kCancelled ? PhaseStatus::kCancelled : PhaseStatus::kFailed,
           reason);
    if (!ended_) {
      ended_ = true;
      out_.status = status;
      out_.reason = out_.phases[*phase_].name + ": " + reason;
    }
    return false;
  }
  void Progress(double fraction) {
    if (m_.progress) {
      m_.progress({planning::PickStage::kPregrasp, std::clamp(fraction, 0.0, 1.0), m_.io->time_s(),
                   out_.phases[*phase_].name, m_.recovering});
    }
  }

  // ---- the servo ----
  /**
   * One control tick: the desired tool pose moves by v_W * tick, the tool follows it by
   * damped least squares; false when cancelled.
   */
  bool ServoTick(const Eigen::Vector3d& v_W);
  void Measure() {
    CompliantPhase& ph = out_.phases[*phase_];
    ph.peak_force_N = std::max(ph.peak_force_N, m_.io->WristWrench().force_N.norm());
    out_.peak_support_force_N = std::max(out_.peak_support_force_N, m_.judge->support_force_N());
  }
  /** Holds the desired pose for a tick (the fingers or the world move). */
  bool Hold() { return ServoTick(Eigen::Vector3d::Zero()); }

  /**
   * A straight tool move to p_goal at `speed` (trapezoid), orientation held, then until the
   * tool is within 3 mm (at most 0.5 s); false when cancelled or the tool lags > 2 cm.
   */
  bool MoveTo(const Eigen::Vector3d& p_goal, double speed, std::string* error);

  /** The fingers to `finger_m` (finger joint position), the arm servoed still. */
  bool MoveFingers(double finger_m);

  // ---- planned motions ----
  /**
   * The runner's validity with the padding of straight motions at most, and blind to the
   * forearm meeting the palm: palm-down poses of tandem_arm hold the wrist flex near its
   * 2 rad limit, where the palm's box comes within millimetres of the forearm's cylinder
   * (self-contact of the kinematic robot, no force in physics), which the checker calls a
   * collision.
   */
  planning::StageValidityFn Validity();

  bool Launch(const Eigen::Isometry3d& X_launch, double finger_m);

  bool Home();

  bool Retreat();

  // ---- primitives ----
  /**
   * Guarded move along -n until the wrist force along n reaches contact_force_N or the
   * fingertips pass depth_limit_m below the support; false ("no_contact") at the limit.
   */
  bool GuardedMove();

  /** Admittance along n around force_setpoint_N: the normal speed, m/s (up positive). */
  double Comply(double force_N, double setpoint_N) const {
    return std::clamp(cp_.admittance_mps_per_N * (force_N - setpoint_N), -cp_.max_servo_speed_mps,
                      cp_.max_servo_speed_mps);
  }

  /** Closes the fingers while the hand keeps contact near force_setpoint_N. */
  bool Close();

  /** Lifts along n and finds the object held (both fingers on it, above the table). */
  bool Lift();

  /**
   * Straight up to the drop height, across to above drop_W, down to it; where the straight
   * line leaves the arm's reach (the servo lags), a planned free motion with the object in
   * hand to the drop pose instead.
   */
  bool Transport();

  /** A planned free motion of the tool to p_goal, orientation R_d_, the held object ignored. */
  bool PlannedTo(const Eigen::Vector3d& p_goal, std::string& error);

  bool Drop();

  /** The launch pose of a grasp centred at p (on the support) with fingers closing along c. */
  Eigen::Isometry3d GraspLaunch(const Eigen::Vector3d& p, const Eigen::Vector3d& c) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = HandRotation(c);
    X.translation() = p + (r_.top_height_m + cp_.launch_clearance_m + cp_.tool_tip_offset_m) * n_;
    return X;
  }

  /**
   * Guarded moves until the fingertips straddle the object (paper 001, 5.1, made to work
   * for a parallel gripper in a pile): when they stop high on something, the hand backs up
   * and the finger that touched goes inward (both touched: the hand opens fully), at most
   * regrasp_attempts times. False when a guarded move failed (no contact, cancelled).
   */
  bool Straddle(const Eigen::Vector3d& close_dir, double& opening);

  /** The grasp's principal axis and closing direction (in the plane) and its pre-shape opening. */
  void GraspShape(Eigen::Vector3d& axis, Eigen::Vector3d& close_dir, double& opening) const;

  /** Push (away from the robot) or pull: the stroke's direction u and its launch pose. */
  Eigen::Isometry3d PushLaunch(bool push, Eigen::Vector3d& u) const;

 public:
  /**
   * What Run would do first, planned and not run (PickRunner::PreviewCompliant): the motion
   * to the launch pose, then the primitive's nominal stroke (down to the support for a grasp;
   * down, then along the push for a push or pull) as the tool's path about 2 cm apart.
   */
  void Preview(PickPreview& pv);

 private:
  bool Grasp();

  /** Lowers onto the support beside the object (guarded), shifting back if it lands on it. */
  bool Push(bool push);

  /** Backs off, then moves along u by push_distance_m, complying along n on contact. */
  bool PushAlong(const Eigen::Vector3d& u);

  PickRunner::Impl& m_;
  const CompliantRequest& r_;
  const CompliantParams& cp_;
  CompliantOutcome& out_;
  bool ended_ = false;  // out_.status is decided (the first failure, or success)
  Eigen::Vector3d n_;
  Eigen::Vector3d p_s_;   // the target projected onto the support
  Eigen::Vector3d away_;  // unit, in the plane: from the robot base toward the target
  Eigen::Matrix3d R_d_ = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d X_d_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_WL_;
  std::optional<size_t> phase_;
  double phase_t0_ = 0;
  int held_ = -1;
  std::vector<Eigen::Vector3d> p_WO0_;  // the judge's object positions when the action started
};

}  // namespace tandem::task::internal

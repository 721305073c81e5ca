// PickRunner::RunCompliant: paper 001's compliant grasp, push and pull (section 5) in physics.
// A planned motion brings the open hand to a launch pose above the target; from there the
// tool frame is servoed once per control tick by damped least squares on the arm's Jacobian
// (velocity-based operational-space control, the paper's [10]) with the wrist force along the
// palm normal as feedback; the outcome is judged by physics.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/internal_pick_runner.h"
#include "app/pick_runner.h"
#include "common/log.h"
#include "scene/kinematics.h"

namespace tandem::app {
namespace {

using internal::Clock;
using internal::Num;
using internal::Since;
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

/** One compliant action in progress on a PickRunner's world. */
class CompliantRun {
 public:
  CompliantRun(PickRunner::Impl& m, const CompliantRequest& r, CompliantOutcome& out)
      : m_(m), r_(r), cp_(m.p.compliant), out_(out), n_(r.support_n_W.normalized()) {
    const Eigen::Vector3d p_B = m.scene.robot.X_WB.translation();
    p_s_ = r.target_W - (n_.dot(r.target_W) + r.support_d) * n_;
    away_ = InPlane(p_s_ - p_B);
    if (away_.squaredNorm() < 1e-12) away_ = InPlane(Eigen::Vector3d::UnitX());
    away_.normalize();
  }

  void Run() {
    const int n = static_cast<int>(m_.scene.objects.size());
    X_WO0_ = m_.world->ObjectPoses();
    const auto& X_WO0 = X_WO0_;
    bool ok = r_.action == "grasp" ? Grasp() : Push(r_.action == "push");
    if (m_.cancel.cancelled()) {
      out_.status = "cancelled";
      out_.reason = "cancelled during " + (phase_ ? out_.phases[*phase_].name : std::string("?"));
      if (phase_) Finish("cancelled", "cancelled");
      ok = false;
    }
    // The object acted on: the held one, else the one that moved most.
    const auto X_WO1 = m_.world->ObjectPoses();
    int most = -1;
    double moved = 0;
    for (int i = 0; i < n; ++i) {
      const double d = (X_WO1[i].translation() - X_WO0[i].translation()).norm();
      if (d > moved) moved = d, most = i;
    }
    if (held_ < 0 && most >= 0 && moved > 0.005) held_ = most;
    if (held_ >= 0) {
      out_.object = m_.scene.objects[held_].name;
      out_.object_moved_m = (X_WO1[held_].translation() - X_WO0[held_].translation()).norm();
    }
    if (ok && out_.status.empty()) out_.status = "success";
  }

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
        scene::LinkPose(*m_.robot, m_.Now(), m_.p.sim.wrist_ft_link, m_.scene.robot.X_WB);
    return n_.dot(X_WF.linear() * m_.world->WristWrench().force_N);
  }

  /** The robot's contacts now, as "link-body 2.1 N, ..." ("nothing" when none). */
  std::string Touching() const {
    std::string s;
    for (const auto& c : m_.world->RobotContacts()) {
      std::string link = c.link;
      if (link.rfind("gripper_", 0) == 0) link = link.substr(8);
      if (link.size() > 5 && link.substr(link.size() - 5) == "_link") link.resize(link.size() - 5);
      s += (s.empty() ? "" : ", ") + link + "-" + c.body + " " + Num(c.normal_force_N) + " N";
    }
    if (m_.world->support_force_N() > 0.05) {
      s += (s.empty() ? "" : ", ") + std::string("support ") + Num(m_.world->support_force_N()) +
           " N";
    }
    return s.empty() ? "nothing" : s;
  }

  // ---- phases ----
  void Begin(const std::string& name) {
    CompliantPhase ph;
    ph.name = name;
    ph.recovery = m_.recovering;
    out_.phases.push_back(ph);
    phase_ = out_.phases.size() - 1;
    phase_t0_ = m_.world->time_s();
    m_.activity = name;
  }
  bool Finish(const std::string& status, const std::string& reason = "") {
    CompliantPhase& ph = out_.phases[*phase_];
    ph.status = status;
    ph.reason = reason;
    ph.sim_time_s = m_.world->time_s() - phase_t0_;
    return status == "done";
  }
  bool Fail(const std::string& status, const std::string& reason) {
    Finish(status == "cancelled" ? "cancelled" : "failed", reason);
    if (out_.status.empty()) {
      out_.status = status;
      out_.reason = out_.phases[*phase_].name + ": " + reason;
    }
    return false;
  }
  void Progress(double fraction) {
    if (m_.progress) {
      m_.progress({PickStage::kPregrasp, std::clamp(fraction, 0.0, 1.0), m_.world->time_s(),
                   out_.phases[*phase_].name, m_.recovering});
    }
  }

  // ---- the servo ----
  /**
   * One control tick: the desired tool pose moves by v_W * tick, the tool follows it by
   * damped least squares; false when cancelled.
   */
  bool ServoTick(const Eigen::Vector3d& v_W) {
    const double dt = m_.p.tick_s;
    X_d_.translation() += v_W * dt;
    std::vector<double> q = m_.Now();
    X_WL_ = scene::ForwardKinematics(*m_.robot, q, m_.scene.robot.X_WB);
    const auto& chain = m_.planner->chain();
    const Eigen::Isometry3d X = X_WL_[chain.tip_link()];
    Eigen::Matrix<double, 6, 1> V;
    V.head<3>() = v_W + cp_.position_gain_per_s * (X_d_.translation() - X.translation());
    const Eigen::AngleAxisd e(X_d_.linear() * X.linear().transpose());
    V.tail<3>() = cp_.rotation_gain_per_s * e.angle() * e.axis();
    const Eigen::MatrixXd J = chain.Jacobian(X_WL_);
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() +
        cp_.dls_damping * cp_.dls_damping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::MatrixXd J_pinv =
        J.transpose() * A.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
    // The arm's redundancy keeps its joints off their limits (palm-down poses of tandem_arm
    // sit near the wrist flex limit): a gradient toward mid-range in the Jacobian's null space.
    const std::vector<double> q_chain = chain.Extract(q);
    Eigen::VectorXd toward_mid = Eigen::VectorXd::Zero(J.cols());
    for (int i = 0; i < J.cols(); ++i) {
      if (chain.is_continuous()[i]) continue;
      const double mid = 0.5 * (chain.lower()[i] + chain.upper()[i]);
      const double half = 0.5 * (chain.upper()[i] - chain.lower()[i]);
      toward_mid[i] = -cp_.null_space_gain_per_s * (q_chain[i] - mid) / std::max(half * half, 1e-6);
    }
    const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(J.cols(), J.cols()) - J_pinv * J;
    Eigen::VectorXd dq = (J_pinv * V + N * toward_mid) * dt;
    // Joint speed limit (the URDF's, or 2 rad/s): scale the whole step, keeping its direction.
    double scale = 1;
    for (int i = 0; i < dq.size(); ++i) {
      const double vmax = m_.robot->joints()[chain.variable_joints()[i]].velocity_limit;
      const double limit = (vmax > 0 ? vmax : 2.0) * dt;
      if (std::abs(dq[i]) > limit) scale = std::min(scale, limit / std::abs(dq[i]));
    }
    std::vector<double> qc = chain.Extract(q);
    for (int i = 0; i < dq.size(); ++i) {
      qc[i] += scale * dq[i];
      // Continuous joints too stay in [-pi, pi]: the planners take no start beyond it.
      qc[i] = std::clamp(qc[i], chain.lower()[i], chain.upper()[i]);
    }
    chain.Insert(qc, q);
    if (!m_.Tick(q)) return false;
    Measure();
    return true;
  }
  void Measure() {
    CompliantPhase& ph = out_.phases[*phase_];
    ph.peak_force_N = std::max(ph.peak_force_N, m_.world->WristWrench().force_N.norm());
    out_.peak_support_force_N = std::max(out_.peak_support_force_N, m_.world->support_force_N());
  }
  /** Holds the desired pose for a tick (the fingers or the world move). */
  bool Hold() { return ServoTick(Eigen::Vector3d::Zero()); }

  /**
   * A straight tool move to p_goal at `speed` (trapezoid), orientation held, then until the
   * tool is within 3 mm (at most 0.5 s); false when cancelled or the tool lags > 2 cm.
   */
  bool MoveTo(const Eigen::Vector3d& p_goal, double speed, std::string* error) {
    X_d_ = Tool();
    X_d_.linear() = R_d_;
    const Eigen::Vector3d start = X_d_.translation();
    const double length = (p_goal - start).norm();
    const Eigen::Vector3d dir =
        length > 1e-9 ? Eigen::Vector3d((p_goal - start) / length) : Eigen::Vector3d::Zero();
    double s = 0, t = 0;
    while (s < length - 1e-9) {
      t += m_.p.tick_s;
      const double v = std::min(
          {speed, cp_.accel_mps2 * t, std::sqrt(2 * cp_.accel_mps2 * (length - s)) + 1e-3});
      const double ds = std::min(v * m_.p.tick_s, length - s);
      s += ds;
      if (!ServoTick(dir * (ds / m_.p.tick_s))) return false;
      Progress(s / std::max(length, 1e-9));
    }
    X_d_.translation() = p_goal;
    for (double w = 0; w < 0.5 && (Tool().translation() - p_goal).norm() > 0.003;
         w += m_.p.tick_s) {
      if (!Hold()) return false;
    }
    const double lag = (Tool().translation() - p_goal).norm();
    if (lag > 0.02) {
      if (error) *error = "the tool stopped " + Num(100 * lag) + " cm short of its goal";
      return false;
    }
    return true;
  }

  /** The fingers to `finger_m` (finger joint position), the arm servoed still. */
  bool MoveFingers(double finger_m) {
    m_.world->SetGripperTarget(finger_m);
    double last = m_.Now()[m_.finger_q];
    int still = 0;
    const double t0 = m_.world->time_s();
    while (m_.world->time_s() - t0 < cp_.gripper_timeout_s && still < 6) {
      if (!Hold()) return false;
      const double f = m_.Now()[m_.finger_q];
      still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
      last = f;
      Progress((m_.world->time_s() - t0) / cp_.gripper_timeout_s);
    }
    return true;
  }

  // ---- planned motions ----
  /**
   * The runner's validity with the padding of straight motions at most, and blind to the
   * forearm meeting the palm: palm-down poses of tandem_arm hold the wrist flex near its
   * 2 rad limit, where the palm's box comes within millimetres of the forearm's cylinder
   * (self-contact of the kinematic robot, no force in physics), which the checker calls a
   * collision.
   */
  planning::StageValidityFn Validity() {
    planning::StageValidityFn valid = m_.Validity();
    const double most = m_.p.plan.linear_padding_m;
    return [this, valid, most](const std::vector<double>& q, ContactMode mode, double padding_m) {
      const double pad = std::min(padding_m, most);
      if (valid(q, mode, pad)) return true;
      sim::CollisionReport report;
      m_.checker->InCollision(q, pad, &report);
      return std::all_of(report.pairs.begin(), report.pairs.end(), [](const auto& pr) {
        const bool forearm_a = pr.a == "forearm_link", forearm_b = pr.b == "forearm_link";
        const bool gripper_a = pr.a.rfind("gripper_", 0) == 0;
        const bool gripper_b = pr.b.rfind("gripper_", 0) == 0;
        return (forearm_a && gripper_b) || (forearm_b && gripper_a);
      });
    };
  }

  bool Launch(const Eigen::Isometry3d& X_launch, double finger_m) {
    Begin("launch");
    const auto t0 = Clock::now();
    m_.target = -1;
    m_.SyncChecker();
    m_.ApplyMode(ContactMode::kFree);
    std::vector<double> q = m_.Now();
    q[m_.finger_q] = std::min(m_.finger_upper, finger_m);
    m_.world->SetGripperTarget(q[m_.finger_q]);
    // An earlier action may have left the arm touching an object (it slipped onto the hand,
    // or home failed): straight up out of the scene first, the planner takes no start in
    // collision.
    std::vector<double> home = q;
    m_.planner->space().Insert(m_.planner->space().Extract(m_.q_home), home);
    const std::string recovered = m_.TowardHome(m_.Validity(), ContactMode::kFree, home);
    if (m_.cancel.cancelled()) return Fail("cancelled", "cancelled");
    q = m_.Now();
    q[m_.finger_q] = std::min(m_.finger_upper, finger_m);
    const auto plan = m_.planner->PlanToPose(PickStage::kPregrasp, q, X_launch, ContactMode::kFree,
                                             m_.Validity(), m_.cancel);
    out_.plan_s += Since(t0);
    if (m_.cancel.cancelled()) return Fail("cancelled", "cancelled while planning");
    if (!plan.ok()) {
      return Fail("unreachable",
                  std::string(planning::StagePlanStatusName(plan.status)) + ": " + plan.reason);
    }
    if (!m_.Follow(m_.planner->space(), plan.trajectory)) return Fail("cancelled", "cancelled");
    R_d_ = X_launch.linear();
    X_d_ = X_launch;
    // The fingers finish opening (or closing to the paddle) before the primitive starts.
    if (!MoveFingers(q[m_.finger_q])) return Fail("cancelled", "cancelled");
    return Finish("done", recovered);
  }

  bool Home() {
    Begin("home");
    const auto t0 = Clock::now();
    m_.SyncChecker();
    m_.target = held_;
    m_.ApplyMode(ContactMode::kFree);
    std::vector<double> home = m_.Now();
    m_.planner->space().Insert(m_.planner->space().Extract(m_.q_home), home);
    ContactMode mode = ContactMode::kFree;
    if (m_.checker->InCollision(m_.Now(), m_.p.plan.linear_padding_m)) {
      mode = ContactMode::kTouchTarget;
    }
    const std::string recovered = m_.TowardHome(Validity(), mode, home);
    if (m_.cancel.cancelled()) return Fail("cancelled", "cancelled");
    const auto plan =
        m_.planner->PlanToJoints(PickStage::kHome, m_.Now(), home, mode, Validity(), m_.cancel);
    out_.plan_s += Since(t0);
    m_.target = -1;
    if (m_.cancel.cancelled()) return Fail("cancelled", "cancelled while planning");
    if (!plan.ok()) {
      // The action's outcome stands; the arm stays where it is.
      std::string why =
          std::string(planning::StagePlanStatusName(plan.status)) + ": " + plan.reason;
      sim::CollisionReport report;
      m_.target = held_;
      if (m_.checker->InCollision(m_.Now(), m_.p.plan.linear_padding_m, &report)) {
        for (const auto& pair : report.pairs) why += " [" + pair.a + " - " + pair.b + "]";
      }
      m_.target = -1;
      return Finish("failed", why);
    }
    if (!m_.Follow(m_.planner->space(), plan.trajectory)) return Fail("cancelled", "cancelled");
    return Finish("done", recovered);
  }

  bool Retreat() {
    Begin("retreat");
    std::string error;
    const Eigen::Vector3d goal = Tool().translation() + cp_.retreat_m * n_;
    if (!MoveTo(goal, cp_.lift_speed_mps, &error)) {
      if (m_.cancel.cancelled()) return Fail("cancelled", "cancelled");
      return Finish("failed", error);
    }
    return Finish("done");
  }

  // ---- primitives ----
  /**
   * Guarded move along -n until the wrist force along n reaches contact_force_N or the
   * fingertips pass depth_limit_m below the support; false ("no_contact") at the limit.
   */
  bool GuardedMove() {
    Begin("guarded_move");
    X_d_ = Tool();
    X_d_.linear() = R_d_;
    const double h0 = TipHeight(Tool());
    const double travel = h0 + cp_.depth_limit_m;
    double force = 0;
    while (true) {
      if (!ServoTick(-cp_.approach_speed_mps * n_)) return Fail("cancelled", "cancelled");
      force = NormalForce();
      const double h = TipHeight(Tool());
      Progress((h0 - h) / std::max(travel, 1e-9));
      if (force >= cp_.contact_force_N) break;
      if (h < -cp_.depth_limit_m) {
        return Fail("no_contact", "no contact force above " + Num(cp_.contact_force_N) +
                                      " N down to " + Num(100 * cp_.depth_limit_m) +
                                      " cm below the support");
      }
    }
    // Stop where contact was made: the desired pose goes back to where the tool is.
    X_d_.translation() = Tool().translation();
    out_.contact_force_N = force;
    out_.contact_height_m = TipHeight(Tool());
    return Finish("done", "stopped on " + Touching());
  }

  /** Admittance along n around force_setpoint_N: the normal speed, m/s (up positive). */
  double Comply(double force_N, double setpoint_N) const {
    return std::clamp(cp_.admittance_mps_per_N * (force_N - setpoint_N), -cp_.max_servo_speed_mps,
                      cp_.max_servo_speed_mps);
  }

  /** Closes the fingers while the hand keeps contact near force_setpoint_N. */
  bool Close() {
    Begin("close");
    m_.world->SetGripperTarget(0.0);
    const double h_floor = out_.contact_height_m - cp_.close_max_descent_m;
    double last = m_.Now()[m_.finger_q];
    int still = 0;
    const double t0 = m_.world->time_s();
    while (m_.world->time_s() - t0 < cp_.gripper_timeout_s && still < 8) {
      double v = Comply(NormalForce(), cp_.force_setpoint_N);
      if (TipHeight(X_d_) <= h_floor) v = std::max(v, 0.0);
      if (!ServoTick(v * n_)) return Fail("cancelled", "cancelled");
      const double f = m_.Now()[m_.finger_q];
      still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
      last = f;
      Progress(1 - f / std::max(m_.finger_upper, 1e-9));
    }
    return Finish("done");
  }

  /** Lifts along n and finds the object held (both fingers on it, above the table). */
  bool Lift() {
    Begin("lift");
    std::string error;
    if (!MoveTo(Tool().translation() + cp_.lift_m * n_, cp_.lift_speed_mps, &error)) {
      return m_.cancel.cancelled() ? Fail("cancelled", "cancelled") : Fail("grasp_failed", error);
    }
    for (int k = 0; k < 10; ++k) {
      if (!Hold()) return Fail("cancelled", "cancelled");
    }
    for (int i = 0; i < static_cast<int>(m_.scene.objects.size()); ++i) {
      if (m_.world->ObjectLifted(i, m_.p.lift_success_m)) {
        held_ = i;
        break;
      }
    }
    out_.lifted = held_ >= 0;
    if (!out_.lifted) {
      return Fail("grasp_failed", "no object in both fingers " + Num(100 * m_.p.lift_success_m) +
                                      " cm above the table after the lift");
    }
    return Finish("done");
  }

  /**
   * Straight up to the drop height, across to above drop_W, down to it; where the straight
   * line leaves the arm's reach (the servo lags), a planned free motion with the object in
   * hand to the drop pose instead.
   */
  bool Transport() {
    Begin("transport");
    const Eigen::Vector3d goal = *r_.drop_W;
    Eigen::Vector3d p = Tool().translation();
    const double z = std::max(p.z(), goal.z());
    std::string error, how;
    for (const Eigen::Vector3d& via :
         {Eigen::Vector3d(p.x(), p.y(), z), Eigen::Vector3d(goal.x(), goal.y(), z), goal}) {
      if (MoveTo(via, cp_.transport_speed_mps, &error)) continue;
      if (m_.cancel.cancelled()) return Fail("cancelled", "cancelled");
      if (!PlannedTo(goal, error)) return Fail("unreachable", error);
      how = "planned: " + error;
      break;
    }
    if (!m_.world->ObjectLifted(held_, m_.p.lift_success_m)) {
      return Fail("grasp_failed", "the object slipped out of the hand during the transport");
    }
    return Finish("done", how);
  }

  /** A planned free motion of the tool to p_goal, orientation R_d_, the held object ignored. */
  bool PlannedTo(const Eigen::Vector3d& p_goal, std::string& error) {
    const auto t0 = Clock::now();
    m_.SyncChecker();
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
    out_.plan_s += Since(t0);
    m_.target = -1;
    if (!plan.ok()) {
      error += "; no plan either: " + std::string(planning::StagePlanStatusName(plan.status)) +
               ": " + plan.reason;
      return false;
    }
    if (!m_.Follow(m_.planner->space(), plan.trajectory)) return false;
    X_d_ = Tool();
    X_d_.linear() = R_d_;
    return true;
  }

  bool Drop() {
    Begin("drop");
    if (!MoveFingers(m_.finger_upper)) return Fail("cancelled", "cancelled");
    for (double t = 0; t < cp_.drop_wait_s; t += m_.p.tick_s) {
      if (!Hold()) return Fail("cancelled", "cancelled");
    }
    const Eigen::Vector3d p_WO = m_.world->ObjectPoses()[held_].translation();
    if (!m_.scene.bin) return Finish("done", "no bin in the scene: dropped at drop_W");
    out_.in_bin = m_.scene.bin->Contains(p_WO);
    if (!out_.in_bin) {
      return Fail("grasp_failed", "the object landed outside the bin, at (" + Num(p_WO.x()) + ", " +
                                      Num(p_WO.y()) + ", " + Num(p_WO.z()) + ") m");
    }
    return Finish("done");
  }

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
  bool Straddle(const Eigen::Vector3d& close_dir, double& opening) {
    const double high = std::max(cp_.straddle_min_m, cp_.straddle_fraction * r_.top_height_m);
    const double widest = 2 * m_.finger_upper;
    for (int attempt = 0;; ++attempt) {
      if (!GuardedMove()) return false;
      if (out_.contact_height_m <= high || attempt >= cp_.regrasp_attempts) return true;
      const double left = m_.world->left_finger_force_N();
      const double right = m_.world->right_finger_force_N();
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
        return m_.cancel.cancelled() ? Fail("cancelled", "cancelled") : Fail("unreachable", error);
      }
      opening = next;
      if (!MoveFingers(0.5 * opening)) return Fail("cancelled", "cancelled");
      Finish("done", why);
    }
  }

  /** The grasp's principal axis and closing direction (in the plane) and its pre-shape opening. */
  void GraspShape(Eigen::Vector3d& axis, Eigen::Vector3d& close_dir, double& opening) const {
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

  /** Push (away from the robot) or pull: the stroke's direction u and its launch pose. */
  Eigen::Isometry3d PushLaunch(bool push, Eigen::Vector3d& u) const {
    u = push ? away_ : Eigen::Vector3d(-away_);
    Eigen::Isometry3d X_launch = Eigen::Isometry3d::Identity();
    X_launch.linear() = HandRotation(n_.cross(u));
    X_launch.translation() =
        p_s_ - cp_.push_standoff_m * u +
        (r_.top_height_m + cp_.launch_clearance_m + cp_.tool_tip_offset_m) * n_;
    return X_launch;
  }

 public:
  /**
   * What Run would do first, planned and not run (PickRunner::PreviewCompliant): the motion
   * to the launch pose, then the primitive's nominal stroke (down to the support for a grasp;
   * down, then along the push for a push or pull) as the tool's path about 2 cm apart.
   */
  void Preview(PickPreview& pv) {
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
    m_.SyncChecker();
    m_.ApplyMode(ContactMode::kFree);
    std::vector<double> q = m_.Now();
    q[m_.finger_q] = std::min(m_.finger_upper, finger_m);
    const auto plan = m_.planner->PlanToPose(PickStage::kPregrasp, q, X_launch, ContactMode::kFree,
                                             m_.Validity(), m_.cancel);
    pv.plan_s = Since(t0);
    pv.grasp_kind = r_.action;
    pv.X_WG = X_launch;
    pv.q_pregrasp = q;
    if (m_.cancel.cancelled()) {
      pv.status = "cancelled";
      return;
    }
    if (!plan.ok()) {
      pv.status = "unreachable";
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
    pv.status = "planned";
  }

 private:
  bool Grasp() {
    Eigen::Vector3d axis, close_dir;
    double opening = 0;
    GraspShape(axis, close_dir, opening);
    if (!Launch(GraspLaunch(p_s_, close_dir), 0.5 * opening)) return false;
    {
      const auto X_WO = m_.world->ObjectPoses();
      for (size_t i = 0; i < X_WO.size(); ++i) {
        const Eigen::Vector3d d = X_WO[i].translation() - p_s_;
        if (InPlane(d).norm() > 0.12) continue;
        TANDEM_LOG(kDebug, "grasp target " << p_s_.transpose() << " opening " << opening << " top "
                                           << r_.top_height_m << ": " << m_.scene.objects[i].name
                                           << " along close " << d.dot(close_dir) << " along axis "
                                           << d.dot(axis));
      }
    }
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
      Finish("done");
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

  /** Lowers onto the support beside the object (guarded), shifting back if it lands on it. */
  bool Push(bool push) {
    Eigen::Vector3d u;
    const Eigen::Isometry3d X_launch = PushLaunch(push, u);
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
        Fail(m_.cancel.cancelled() ? "cancelled" : "unreachable", error);
        break;
      }
      Finish("done", "the fingertips landed on the object; moved back 2.5 cm");
    }
    if (m_.cancel.cancelled()) return false;
    if (ok) ok = PushAlong(u);
    if (m_.cancel.cancelled()) return false;
    m_.recovering = !ok;
    if (!Retreat()) return false;
    Home();
    if (!ok) return false;
    // Judged in Run: an object moved at least moved_success_m.
    const auto X_WO = m_.world->ObjectPoses();
    double most = 0;
    for (size_t i = 0; i < X_WO.size(); ++i) {
      most = std::max(most, (X_WO[i].translation() - X_WO0_[i].translation()).norm());
    }
    if (most < cp_.moved_success_m) {
      out_.status = "nothing_moved";
      out_.reason = "push: no object moved " + Num(100 * cp_.moved_success_m) +
                    " cm or more (most: " + Num(100 * most) + " cm)";
      return false;
    }
    return true;
  }

  /** Backs off, then moves along u by push_distance_m, complying along n on contact. */
  bool PushAlong(const Eigen::Vector3d& u) {
    Begin("push");
    std::string error;
    if (!MoveTo(Tool().translation() + cp_.push_backoff_m * n_, cp_.approach_speed_mps, &error)) {
      return m_.cancel.cancelled() ? Fail("cancelled", "cancelled") : Fail("unreachable", error);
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
      if (!ServoTick(u * (ds / m_.p.tick_s) + vn * n_)) return Fail("cancelled", "cancelled");
      Progress(s / length);
    }
    return Finish("done");
  }

  PickRunner::Impl& m_;
  const CompliantRequest& r_;
  const CompliantParams& cp_;
  CompliantOutcome& out_;
  Eigen::Vector3d n_;
  Eigen::Vector3d p_s_;   // the target projected onto the support
  Eigen::Vector3d away_;  // unit, in the plane: from the robot base toward the target
  Eigen::Matrix3d R_d_ = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d X_d_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_WL_;
  std::optional<size_t> phase_;
  double phase_t0_ = 0;
  int held_ = -1;
  std::vector<Eigen::Isometry3d> X_WO0_;  // object poses when the action started
};

}  // namespace internal

CompliantOutcome PickRunner::RunCompliant(
    const CompliantRequest& request, const CancelToken& cancel,
    const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  CompliantOutcome out;
  out.action = request.action;
  if (const std::string why = Invalid(request); !why.empty()) {
    out.status = "invalid_request";
    out.reason = why;
    return out;
  }
  m.BeginAction(cancel, progress);
  Settle();
  m.touching.clear();
  const double sim0 = m.world->time_s();
  internal::CompliantRun run(m, request, out);
  run.Run();
  if (m.attached) m.ApplyMode(ContactMode::kFree);
  m.target = -1;
  m.recovering = false;
  m.activity.clear();
  out.sim_time_s = m.world->time_s() - sim0;
  out.wall_s = Since(t0);
  return out;
}

PickPreview PickRunner::PreviewCompliant(const CompliantRequest& request,
                                         const CancelToken& cancel) {
  Impl& m = *impl_;
  PickPreview pv;
  pv.grasp_kind = request.action;
  if (const std::string why = Invalid(request); !why.empty()) {
    pv.status = "invalid_request";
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

std::string CompliantOutcomeToJson(const CompliantOutcome& o) {
  nlohmann::json j;
  j["action"] = o.action;
  j["status"] = o.status;
  j["success"] = o.success();
  j["reason"] = o.reason;
  j["object"] = o.object;
  j["lifted"] = o.lifted;
  j["in_bin"] = o.in_bin;
  j["object_moved_m"] = o.object_moved_m;
  j["contact_force_N"] = o.contact_force_N;
  j["contact_height_m"] = o.contact_height_m;
  j["peak_support_force_N"] = o.peak_support_force_N;
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& p : o.phases) {
    phases.push_back({{"name", p.name},
                      {"status", p.status},
                      {"reason", p.reason},
                      {"sim_time_s", p.sim_time_s},
                      {"peak_force_N", p.peak_force_N},
                      {"recovery", p.recovery}});
  }
  j["phases"] = phases;
  j["plan_ms"] = 1e3 * o.plan_s;
  j["sim_time_s"] = o.sim_time_s;
  j["wall_s"] = o.wall_s;
  return j.dump(2);
}

}  // namespace tandem::app

// CompliantRun's motions: phases as they are reported, the tool servo (damped least squares
// on the arm's Jacobian, once per control tick), straight tool moves, the fingers, and the
// planned motions to the launch pose, back and home.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/log.h"
#include "task/internal_compliant_run.h"

namespace tandem::task::internal {

using planning::ContactMode;
using planning::PickStage;

std::string CompliantRun::Touching() const {
  std::string s;
  for (const auto& c : m_.judge->RobotContacts()) {
    std::string link = c.link;
    if (link.rfind("gripper_", 0) == 0) link = link.substr(8);
    if (link.size() > 5 && link.substr(link.size() - 5) == "_link") link.resize(link.size() - 5);
    s += (s.empty() ? "" : ", ") + link + "-" + c.body + " " + Num(c.normal_force_N) + " N";
  }
  if (m_.judge->support_force_N() > 0.05) {
    s +=
        (s.empty() ? "" : ", ") + std::string("support ") + Num(m_.judge->support_force_N()) + " N";
  }
  return s.empty() ? "nothing" : s;
}

void CompliantRun::Begin(const std::string& name) {
  CompliantPhase ph;
  ph.name = name;
  ph.recovery = m_.recovering;
  out_.phases.push_back(ph);
  phase_ = out_.phases.size() - 1;
  phase_t0_ = m_.io->time_s();
  m_.activity = name;
}

bool CompliantRun::ServoTick(const Eigen::Vector3d& v_W) {
  const double dt = m_.p.tick_s;
  X_d_.translation() += v_W * dt;
  std::vector<double> q = m_.Now();
  X_WL_ = scene::ForwardKinematics(*m_.robot, q, m_.placement.X_WB);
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

bool CompliantRun::MoveTo(const Eigen::Vector3d& p_goal, double speed, std::string* error) {
  X_d_ = Tool();
  X_d_.linear() = R_d_;
  const Eigen::Vector3d start = X_d_.translation();
  const double length = (p_goal - start).norm();
  const Eigen::Vector3d dir =
      length > 1e-9 ? Eigen::Vector3d((p_goal - start) / length) : Eigen::Vector3d::Zero();
  double s = 0, t = 0;
  while (s < length - 1e-9) {
    t += m_.p.tick_s;
    const double v =
        std::min({speed, cp_.accel_mps2 * t, std::sqrt(2 * cp_.accel_mps2 * (length - s)) + 1e-3});
    const double ds = std::min(v * m_.p.tick_s, length - s);
    s += ds;
    if (!ServoTick(dir * (ds / m_.p.tick_s))) return false;
    Progress(s / std::max(length, 1e-9));
  }
  X_d_.translation() = p_goal;
  for (double w = 0; w < 0.5 && (Tool().translation() - p_goal).norm() > 0.003; w += m_.p.tick_s) {
    if (!Hold()) return false;
  }
  const double lag = (Tool().translation() - p_goal).norm();
  if (lag > 0.02) {
    if (error) *error = "the tool stopped " + Num(100 * lag) + " cm short of its goal";
    return false;
  }
  return true;
}

bool CompliantRun::MoveFingers(double finger_m) {
  m_.io->SetGripperTarget(finger_m);
  double last = m_.Now()[m_.finger_q];
  int still = 0;
  const double t0 = m_.io->time_s();
  while (m_.io->time_s() - t0 < cp_.gripper_timeout_s && still < 6) {
    if (!Hold()) return false;
    const double f = m_.Now()[m_.finger_q];
    still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
    last = f;
    Progress((m_.io->time_s() - t0) / cp_.gripper_timeout_s);
  }
  return true;
}

planning::StageValidityFn CompliantRun::Validity() {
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

bool CompliantRun::Launch(const Eigen::Isometry3d& X_launch, double finger_m) {
  Begin("launch");
  const auto t0 = Clock::now();
  m_.target = -1;
  m_.ApplyMode(ContactMode::kFree);
  std::vector<double> q = m_.Now();
  q[m_.finger_q] = std::min(m_.finger_upper, finger_m);
  m_.io->SetGripperTarget(q[m_.finger_q]);
  // An earlier action may have left the arm touching an object (it slipped onto the hand,
  // or home failed): straight up out of the scene first, the planner takes no start in
  // collision.
  std::vector<double> home = q;
  m_.planner->space().Insert(m_.planner->space().Extract(m_.q_home), home);
  const std::string recovered = m_.TowardHome(m_.Validity(), ContactMode::kFree, home);
  if (m_.cancel.cancelled()) return Fail(CompliantStatus::kCancelled, "cancelled");
  q = m_.Now();
  q[m_.finger_q] = std::min(m_.finger_upper, finger_m);
  const auto plan = m_.planner->PlanToPose(PickStage::kPregrasp, q, X_launch, ContactMode::kFree,
                                           m_.Validity(), m_.cancel);
  out_.plan_s += SecondsSince(t0);
  if (m_.cancel.cancelled()) return Fail(CompliantStatus::kCancelled, "cancelled while planning");
  if (!plan.ok()) {
    return Fail(CompliantStatus::kUnreachable,
                std::string(planning::StagePlanStatusName(plan.status)) + ": " + plan.reason);
  }
  if (!m_.Follow(m_.planner->space(), plan.trajectory))
    return Fail(CompliantStatus::kCancelled, "cancelled");
  R_d_ = X_launch.linear();
  X_d_ = X_launch;
  // The fingers finish opening (or closing to the paddle) before the primitive starts.
  if (!MoveFingers(q[m_.finger_q])) return Fail(CompliantStatus::kCancelled, "cancelled");
  return Finish(PhaseStatus::kDone, recovered);
}

bool CompliantRun::Home() {
  Begin("home");
  const auto t0 = Clock::now();
  m_.target = held_;
  m_.ApplyMode(ContactMode::kFree);
  std::vector<double> home = m_.Now();
  m_.planner->space().Insert(m_.planner->space().Extract(m_.q_home), home);
  ContactMode mode = ContactMode::kFree;
  if (m_.checker->InCollision(m_.Now(), m_.p.plan.linear_padding_m)) {
    mode = ContactMode::kTouchTarget;
  }
  const std::string recovered = m_.TowardHome(Validity(), mode, home);
  if (m_.cancel.cancelled()) return Fail(CompliantStatus::kCancelled, "cancelled");
  const auto plan =
      m_.planner->PlanToJoints(PickStage::kHome, m_.Now(), home, mode, Validity(), m_.cancel);
  out_.plan_s += SecondsSince(t0);
  m_.target = -1;
  if (m_.cancel.cancelled()) return Fail(CompliantStatus::kCancelled, "cancelled while planning");
  if (!plan.ok()) {
    // The action's outcome stands; the arm stays where it is.
    std::string why = std::string(planning::StagePlanStatusName(plan.status)) + ": " + plan.reason;
    sim::CollisionReport report;
    m_.target = held_;
    if (m_.checker->InCollision(m_.Now(), m_.p.plan.linear_padding_m, &report)) {
      for (const auto& pair : report.pairs) why += " [" + pair.a + " - " + pair.b + "]";
    }
    m_.target = -1;
    return Finish(PhaseStatus::kFailed, why);
  }
  if (!m_.Follow(m_.planner->space(), plan.trajectory))
    return Fail(CompliantStatus::kCancelled, "cancelled");
  return Finish(PhaseStatus::kDone, recovered);
}

bool CompliantRun::Retreat() {
  Begin("retreat");
  std::string error;
  const Eigen::Vector3d goal = Tool().translation() + cp_.retreat_m * n_;
  if (!MoveTo(goal, cp_.lift_speed_mps, &error)) {
    if (m_.cancel.cancelled()) return Fail(CompliantStatus::kCancelled, "cancelled");
    return Finish(PhaseStatus::kFailed, error);
  }
  return Finish(PhaseStatus::kDone);
}

}  // namespace tandem::task::internal

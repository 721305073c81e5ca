// PickRunner::RunMotion: the recovery motions of issue 9, item 6 (home, gripper, joint jog) in
// the robot's physics world, each checked for collisions before it moves and stopped within a
// control tick by the cancel token.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "task/internal_pick_runner.h"
#include "task/pick_runner.h"

namespace tandem::task {
namespace {

using internal::Clock;
using planning::ContactMode;
using planning::PickStage;

}  // namespace

const char* MotionKindName(MotionRequest::Kind kind) {
  switch (kind) {
    case MotionRequest::Kind::kHome:
      return "home";
    case MotionRequest::Kind::kGripper:
      return "gripper";
    case MotionRequest::Kind::kJog:
      return "jog";
  }
  return "unknown";
}

std::string PickRunner::Impl::TowardHome(const planning::StageValidityFn& valid,
                                         ContactMode contact, const std::vector<double>& home) {
  std::string recovered;
  std::vector<double> q = Now();
  const double dt = p.tick_s;
  for (double t = 0; t < 2.0 && !valid(q, contact, 0.0); t += dt) {
    const double a = std::min(1.0, dt / std::max(2.0 - t, dt));
    for (size_t i = 0; i < q.size(); ++i) {
      if (static_cast<int>(i) != finger_q) q[i] += a * (home[i] - q[i]);
    }
    if (!Tick(q)) return recovered;
    q = Now();
    recovered = "started in collision: joints moved toward home first";
  }
  return recovered;
}

std::set<std::pair<std::string, std::string>> PickRunner::Impl::CollidingPairs(
    const std::vector<double>& q) const {
  sim::CollisionReport report;
  std::set<std::pair<std::string, std::string>> pairs;
  if (checker->InCollision(q, p.plan.linear_padding_m, &report)) {
    for (const auto& pair : report.pairs) pairs.insert({pair.a, pair.b});
  }
  return pairs;
}

namespace internal {

/** Runs one MotionRequest on a PickRunner's state; fills the outcome. */
class MotionRun {
 public:
  MotionRun(PickRunner::Impl& m, const MotionRequest& r, MotionOutcome& out)
      : m_(m), r_(r), out_(out) {}

  void Run() {
    out_.kind = MotionKindName(r_.kind);
    m_.UseTarget(std::nullopt);
    m_.ApplyMode(ContactMode::kFree);
    switch (r_.kind) {
      case MotionRequest::Kind::kHome:
        Home();
        break;
      case MotionRequest::Kind::kGripper:
        Gripper();
        break;
      case MotionRequest::Kind::kJog:
        Jog();
        break;
    }
    if (m_.cancel.cancelled()) {
      out_.status = MotionStatus::kCancelled;
      ended_ = true;
      out_.reason = "cancelled during the " + out_.kind + " motion: the arm holds where it is";
    }
  }

 private:
  void Progress(double fraction) {
    if (m_.progress) {
      m_.progress({PickStage::kHome, std::clamp(fraction, 0.0, 1.0), m_.io->time_s(), out_.kind});
    }
  }

  /** The first call decides the outcome. */
  void Done(MotionStatus status, const std::string& reason = "") {
    if (!ended_) out_.status = status;
    ended_ = true;
    if (out_.reason.empty()) out_.reason = reason;
  }

  void Home() {
    const auto t0 = Clock::now();
    std::vector<double> home = m_.Now();
    m_.planner->space().Insert(m_.planner->space().Extract(m_.q_home), home);
    // After an e-stop the hand may rest on (or hold) an object: that one may be touched.
    ContactMode contact = ContactMode::kFree;
    const auto& objects = m_.planning.scene.objects;
    for (const auto& [a, b] : m_.CollidingPairs(m_.Now())) {
      for (size_t i = 0; i < objects.size(); ++i) {
        if (a == objects[i].name || b == objects[i].name) {
          m_.UseTarget(m_.planning.object_ids[i]);
          contact = ContactMode::kTouchTarget;
        }
      }
    }
    const std::string recovered = m_.TowardHome(m_.Validity(), contact, home);
    if (m_.cancel.cancelled()) return;
    const auto plan = m_.planner->PlanToJoints(PickStage::kHome, m_.Now(), home, contact,
                                               m_.Validity(), m_.cancel);
    out_.plan_s = SecondsSince(t0);
    if (m_.cancel.cancelled()) return;
    if (!plan.ok()) {
      std::string why = "no collision-free path home: " +
                        std::string(planning::StagePlanStatusName(plan.status)) + ": " +
                        plan.reason;
      for (const auto& [a, b] : m_.CollidingPairs(m_.Now())) {
        why += " [";
        why += a;
        why += " - ";
        why += b;
        why += "]";
      }
      m_.UseTarget(std::nullopt);
      return Done(MotionStatus::kBlocked, why + "; jog the arm free first");
    }
    m_.stage = PickStage::kHome;
    if (!m_.Follow(m_.planner->space(), plan.trajectory)) return;
    m_.UseTarget(std::nullopt);
    Done(MotionStatus::kSuccess, recovered);
  }

  void Gripper() {
    const double goal = r_.open ? m_.finger_upper : 0.0;
    m_.io->SetGripperTarget(goal);
    const std::vector<double> q = m_.Now();
    const double t0 = m_.io->time_s();
    double last = q[m_.finger_q];
    int still = 0;
    // Done when the fingers reach the command or stop on something (the force limit).
    while (m_.io->time_s() - t0 < m_.p.gripper_timeout_s && still < 6) {
      if (!m_.Tick(q)) return;
      const double f = m_.Now()[m_.finger_q];
      still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
      last = f;
      Progress(std::abs(f - q[m_.finger_q]) / std::max(std::abs(goal - q[m_.finger_q]), 1e-6));
    }
    const double f = m_.Now()[m_.finger_q];
    const bool reached = std::abs(f - goal) < 2e-3;
    Done(MotionStatus::kSuccess,
         reached ? ""
                 : "the fingers stopped at " + internal::Num(200 * f) + " cm apart (on something)");
  }

  void Jog() {
    const planning::JointSpace& space = m_.planner->space();
    const auto it = std::find(space.names.begin(), space.names.end(), r_.joint);
    if (it == space.names.end()) {
      std::string names;
      for (const auto& n : space.names) names += (names.empty() ? "" : ", ") + n;
      return Done(MotionStatus::kInvalidRequest,
                  "motion.joint: '" + r_.joint + "' cannot be jogged (joints: " + names + ")");
    }
    const int k = static_cast<int>(it - space.names.begin());
    const auto joint = m_.robot->FindJoint(r_.joint);
    const bool prismatic = joint && m_.robot->joints()[*joint].type == scene::JointType::kPrismatic;
    const double unit = prismatic ? 0.1 : 1.0;  // m per rad of the jog limits
    const double max_jog = m_.p.motion.max_jog * unit;
    if (!std::isfinite(r_.delta) || r_.delta == 0 || std::abs(r_.delta) > max_jog) {
      return Done(MotionStatus::kInvalidRequest, "motion.delta_rad: must be non-zero and at most " +
                                                     internal::Num(max_jog) +
                                                     (prismatic ? " m" : " rad") + " in magnitude");
    }
    const int qi = space.q_indices[k];
    std::vector<double> q = m_.Now();
    const double from = q[qi];
    double to = std::clamp(from + r_.delta, space.lower[k], space.upper[k]);
    std::string note;
    if (std::abs(to - from) < 1e-6) {
      return Done(MotionStatus::kAtLimit,
                  r_.joint + " is at its " + (r_.delta > 0 ? "upper" : "lower") + " limit (" +
                      internal::Num(r_.delta > 0 ? space.upper[k] : space.lower[k]) + ")");
    }
    if (to != from + r_.delta) {
      note = "stopped at the " + std::string(r_.delta > 0 ? "upper" : "lower") + " limit";
    }
    // Check the straight joint path before moving: stop before the first state that touches
    // something new (a start already in contact may stay in that contact).
    const auto t0 = Clock::now();
    const auto start_pairs = m_.CollidingPairs(q);
    const double step = m_.p.motion.jog_check_step * unit;
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(to - from) / step)));
    double free_to = from;
    std::string blocked;
    for (int i = 1; i <= n; ++i) {
      std::vector<double> qs = q;
      qs[qi] = from + (to - from) * i / n;
      for (const auto& pair : m_.CollidingPairs(qs)) {
        if (!start_pairs.count(pair)) blocked = pair.first + " - " + pair.second;
      }
      if (!blocked.empty()) break;
      free_to = qs[qi];
    }
    out_.plan_s = SecondsSince(t0);
    if (std::abs(free_to - from) < 1e-6) {
      return Done(MotionStatus::kBlocked,
                  "a jog of " + r_.joint + " would collide at once (" + blocked + ")");
    }
    // Slowly, tick by tick.
    const double speed = m_.p.motion.jog_speed * unit;
    const double length = std::abs(free_to - from);
    const double dir = free_to > from ? 1.0 : -1.0;
    for (double s = 0; s < length;) {
      s = std::min(length, s + speed * m_.p.tick_s);
      q[qi] = from + dir * s;
      if (!m_.Tick(q)) return;
      Progress(s / length);
    }
    for (double t = 0; t < m_.p.hold_s; t += m_.p.tick_s) {
      if (!m_.Tick(q)) return;
    }
    out_.moved = m_.Now()[qi] - from;
    if (!blocked.empty()) {
      return Done(MotionStatus::kBlocked, "stopped " + internal::Num(length) +
                                              (prismatic ? " m" : " rad") +
                                              " along, before a collision (" + blocked + ")");
    }
    Done(MotionStatus::kSuccess, note);
  }

  PickRunner::Impl& m_;
  const MotionRequest& r_;
  MotionOutcome& out_;
  bool ended_ = false;  // out_.status is decided (the first Done)
};

}  // namespace internal

MotionOutcome PickRunner::RunMotion(const MotionRequest& request, const CancelToken& cancel,
                                    const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  MotionOutcome out;
  m.BeginAction(cancel, progress);
  m.activity = MotionKindName(request.kind);
  Settle();
  const double sim0 = m.io->time_s();
  internal::MotionRun run(m, request, out);
  run.Run();
  m.UseTarget(std::nullopt);
  m.activity.clear();
  out.sim_time_s = m.io->time_s() - sim0;
  out.wall_s = SecondsSince(t0);
  return out;
}

std::vector<std::string> PickRunner::JogJoints() const { return impl_->planner->space().names; }

}  // namespace tandem::task

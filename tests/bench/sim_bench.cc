// Physics benchmark (issue 4): real-time factor of SimWorld headless on the default scene,
// (a) resting (the robot at home, every object standing) and (b) a scripted pick (a side
// grasp of the soup can: approach, close, lift, hold, at PickRunner's 1/60 s ticks with its
// per-tick contact queries), each with the old SimParams and the current defaults, measured
// in the same run and reported as ratios. "Old" is the five settings that the sleeping and
// islands change (issue 4, commit 7f8c282) gave new defaults, set back to their values before:
// Bullet's own sleeping rule (0.8 m/s, 1 rad/s for 2 s; now 0.01 m/s, 0.1 rad/s for 0.25 s),
// Bullet's islands from overlapping broadphase boxes (now from contact points), the floor
// as an infinite plane (now a box), friction along the sliding direction only (now two
// directions) and rolling friction 0.002 m (now 0.005). Everything else is the same in
// both, as that change left them: solver iterations, object hulls (slabs, sectors, margin),
// the time step, the per-tick queries (SimWorld caches none) and the gripper's support
// springs (added later, issue 5; with the floor a plane they leave the floor out, which the
// gripper never reaches here).
// Plain main, prints; no timed assertions.
// Usage: sim_bench [repeats]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "common/stopwatch.h"
#include "planning/ik.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "scene/world.h"
#include "sim/ground_truth.h"
#include "sim/sim_world.h"

namespace {

using namespace tandem;
using Clock = std::chrono::steady_clock;

/** This thread's CPU time, s: on a shared machine it counts only what this run computed. */
double CpuNow() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

constexpr double kTick_s = 1.0 / 60.0;  // PickRunner's control tick

struct Setup {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q_home;
};

/** What one run measured: simulated and wall seconds of the timed part, and the outcome. */
struct Result {
  double sim_s = 0, wall_s = 0, cpu_s = 0, build_s = 0, settle_wall_s = 0, settle_sim_s = 0;
  bool lifted = false;
  long queries = 0;        // contacts found by the per-tick queries (keeps them from being elided)
  double max_drift_m = 0;  // largest displacement of a non-target object
  double rtf() const { return sim_s / std::max(1e-9, wall_s); }
  double cpu_rtf() const { return sim_s / std::max(1e-9, cpu_s); }
};

/** PickRunner's per-tick queries: every robot contact, and the target against each finger. */
int Queries(const sim::SimWorld& w, const sim::SimParams& p, int target) {
  int n = static_cast<int>(w.RobotContacts().size());
  if (target >= 0) {
    n += w.ObjectTouchesLink(target, p.left_finger_link) ? 1 : 0;
    n += w.ObjectTouchesLink(target, p.right_finger_link) ? 1 : 0;
  }
  return n;
}

double MaxDrift(const sim::SimWorld& w, const scene::Scene& s, int skip) {
  double d = 0;
  const auto poses = sim::TrueObjectPoses(w);
  for (size_t i = 0; i < poses.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    d = std::max(d, (poses[i].translation() - s.objects[i].X_WO.translation()).norm());
  }
  return d;
}

Result Resting(const Setup& su, const sim::SimParams& p, double sim_s) {
  Result r;
  auto t0 = Clock::now();
  sim::SimWorld w(su.scene, *su.robot, su.q_home, p);
  r.build_s = tandem::SecondsSince(t0);
  t0 = Clock::now();
  r.settle_sim_s = w.Settle(3.0);
  r.settle_wall_s = tandem::SecondsSince(t0);
  t0 = Clock::now();
  const double c0 = CpuNow();
  const double t_end = w.time_s() + sim_s;
  while (w.time_s() < t_end) {
    w.SetJointTargets(su.q_home);
    w.Step(kTick_s);
    r.queries += Queries(w, p, -1);
  }
  r.wall_s = tandem::SecondsSince(t0);
  r.cpu_s = CpuNow() - c0;
  r.sim_s = sim_s;
  r.max_drift_m = MaxDrift(w, su.scene, -1);
  return r;
}

int ObjectIndex(const scene::Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void Hold(sim::SimWorld& w, const sim::SimParams& p, int target, double duration_s, long* queries) {
  const std::vector<double> q = w.joint_positions();
  for (double t = 0; t < duration_s - 0.5 * kTick_s; t += kTick_s) {
    w.SetJointTargets(q);
    w.Step(kTick_s);
    *queries += Queries(w, p, target);
  }
}

/** The side grasp of the soup can of sim_world_test, at control ticks; IK time excluded. */
Result Pick(const Setup& su, const sim::SimParams& p) {
  Result r;
  const int can = ObjectIndex(su.scene, "soup_can");
  const Eigen::Vector3d p_can = su.scene.objects[can].X_WO.translation();
  const planning::KinematicChain chain(*su.robot, "torso_lift_link", "gripper_tool_frame");
  const int finger_q = su.robot->joints()[*su.robot->FindJoint(p.finger_joint)].q_index;
  Eigen::Isometry3d X_grasp = Eigen::Isometry3d::Identity();
  X_grasp.translation() = p_can + Eigen::Vector3d(0, 0, 0.06);
  Eigen::Isometry3d X_pre = X_grasp;
  X_pre.translation().x() -= 0.12;
  Eigen::Isometry3d X_up = X_grasp;
  X_up.translation().z() += 0.12;
  std::vector<double> q = su.q_home;
  q[finger_q] = 0.045;
  q = planning::SolveIk(chain, X_pre, q).q;
  // Each segment's IK is solved before its ticks run and left out of the timing.
  auto t0 = Clock::now();
  sim::SimWorld w(su.scene, *su.robot, q, p);
  r.build_s = tandem::SecondsSince(t0);
  w.SetGripperTarget(0.045);
  t0 = Clock::now();
  r.settle_sim_s = w.Settle(2.0);
  r.settle_wall_s = tandem::SecondsSince(t0);
  const double sim0 = w.time_s();
  double ik_s = 0, ik_cpu_s = 0;
  const auto move = [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    const auto t_ik = Clock::now();
    const double c_ik = CpuNow();
    std::vector<std::vector<double>> qs;
    for (int k = 1; k <= 12; ++k) {
      Eigen::Isometry3d X = a;
      X.translation() += (b.translation() - a.translation()) * k / 12;
      const auto ik = planning::SolveIk(chain, X, q);
      if (ik.status == planning::IkStatus::kSolved) q = ik.q;
      qs.push_back(q);
    }
    ik_s += tandem::SecondsSince(t_ik);
    ik_cpu_s += CpuNow() - c_ik;
    for (auto& qk : qs) {
      qk[finger_q] = w.joint_positions()[finger_q];
      for (int t = 0; t < 3; ++t) {  // 0.05 s a waypoint
        w.SetJointTargets(qk);
        w.Step(kTick_s);
        r.queries += Queries(w, p, can);
      }
    }
  };
  t0 = Clock::now();
  const double c0 = CpuNow();
  move(X_pre, X_grasp);
  w.SetGripperTarget(0.0);
  Hold(w, p, can, 1.2, &r.queries);
  move(X_grasp, X_up);
  Hold(w, p, can, 2.0, &r.queries);
  r.wall_s = tandem::SecondsSince(t0) - ik_s;
  r.cpu_s = CpuNow() - c0 - ik_cpu_s;
  r.sim_s = w.time_s() - sim0;
  r.lifted = w.ObjectLifted(can);
  r.max_drift_m = MaxDrift(w, su.scene, can);
  return r;
}

void Print(const char* label, const Result& r) {
  std::printf(
      "  %-4s %5.2f s simulated in %6.3f s wall, %6.3f s CPU: real-time factor %5.1fx wall, "
      "%5.1fx CPU  (build %.0f ms, settle %.2f s, lifted %d, others moved <= %.1f mm)\n",
      label, r.sim_s, r.wall_s, r.cpu_s, r.rtf(), r.cpu_rtf(), 1e3 * r.build_s, r.settle_sim_s,
      r.lifted, 1e3 * r.max_drift_m);
}

/** The best (fastest by CPU time) of several runs. */
struct Best {
  Result rest, pick;
  void Add(const Result& rest_run, const Result& pick_run) {
    if (rest.cpu_s == 0 || rest_run.cpu_rtf() > rest.cpu_rtf()) rest = rest_run;
    if (pick.cpu_s == 0 || pick_run.cpu_rtf() > pick.cpu_rtf()) pick = pick_run;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  Setup su;
  su.scene = scene::LoadSceneFile(scene::DefaultScenePath());
  su.robot = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(su.scene.robot));
  su.q_home = scene::InitialJointPositions(*su.robot, su.scene.robot);

  const sim::SimParams now;
  // The parameters before sleeping, contact islands, the floor box, two friction
  // directions and more rolling friction (see the header): Bullet's own sleeping rule and
  // islands, an infinite floor plane.
  sim::SimParams old = now;
  old.sleep_linear_mps = 0.8;
  old.sleep_angular_radps = 1.0;
  old.sleep_after_s = 2.0;
  old.contact_islands = false;
  old.floor_box = false;
  old.two_friction_directions = false;
  old.object_rolling_friction = 0.002;
  std::printf(
      "sim_bench: default scene, %zu objects, %.0f Hz physics, %.0f Hz control ticks; "
      "%d interleaved repeats, the best of each reported\n",
      su.scene.objects.size(), 1.0 / now.time_step_s, 1.0 / kTick_s, repeats);
  std::printf(
      "old: sleeping %.2f m/s, %.1f rad/s for %.2f s, Bullet's islands, floor plane, one "
      "friction direction, rolling friction %.3f m; new: %.2f m/s, %.1f rad/s for %.2f s, "
      "contact islands, floor box, two friction directions, %.3f m; both: %d solver "
      "iterations, %d slabs\n",
      old.sleep_linear_mps, old.sleep_angular_radps, old.sleep_after_s, old.object_rolling_friction,
      now.sleep_linear_mps, now.sleep_angular_radps, now.sleep_after_s, now.object_rolling_friction,
      now.solver_iterations, now.object_slabs);
  Best b_old, b_now;
  for (int i = 0; i < repeats; ++i) {  // interleaved: a shared machine's load hits both
    b_old.Add(Resting(su, old, 5.0), Pick(su, old));
    b_now.Add(Resting(su, now, 5.0), Pick(su, now));
  }
  std::printf("(a) resting scene, robot at home, 5 s after settling\n");
  Print("old", b_old.rest);
  Print("new", b_now.rest);
  std::printf("(b) scripted side grasp and lift of the soup can, with PickRunner's queries\n");
  Print("old", b_old.pick);
  Print("new", b_now.pick);
  std::printf(
      "speed-up new / old (CPU time): resting %.1fx, pick %.1fx; (wall time): resting %.1fx, "
      "pick %.1fx\n",
      b_now.rest.cpu_rtf() / b_old.rest.cpu_rtf(), b_now.pick.cpu_rtf() / b_old.pick.cpu_rtf(),
      b_now.rest.rtf() / b_old.rest.rtf(), b_now.pick.rtf() / b_old.pick.rtf());
  return 0;
}

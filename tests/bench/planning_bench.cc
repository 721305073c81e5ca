// Planning benchmark (issue 4): planning time and success over 100 random reachable grasp
// queries in the default scene (IK then planning from home, Bullet validity at 1 cm
// padding) for RRTConnect, RRT and KPIECE1, against a cheap baseline measured in the same
// run: RRTConnect with a sphere checker (link bounding spheres against the table top and the
// objects' boxes, no self collisions), which shows what planning costs beyond collision
// checking. Every compared median and p95 is taken over the queries that both compared
// configurations solved (their count printed): a query one of them fails (a goal invalid for
// the sphere checker returns at once, a timeout costs the whole budget) would otherwise move
// its figures for reasons other than speed. Each run's all-queries figures are printed too,
// labelled. Also time per collision check (Bullet vs spheres) and the physics real-time
// factor headless. Plain main, prints; no timed assertions. Usage: planning_bench [queries] [seed]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/stopwatch.h"
#include "planning/ik.h"
#include "planning/joint_space_planner.h"
#include "planning/trajectory.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "scene/world.h"
#include "sim/collision_checker.h"
#include "sim/sim_world.h"

namespace {

using namespace tandem;
using Clock = std::chrono::steady_clock;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::lround(p * (v.size() - 1))));
  return v[i];
}

/** One planning run of every query with one planner and checker. */
struct Run {
  const char* label;
  const char* planner;
  const planning::ValidityFn* valid;
  std::vector<bool> solved;     // per query
  std::vector<double> plan_s;   // per query: planning time
  std::vector<double> total_s;  // per query: planning and simplification, wall
};

/** Median and p95 of `v` over the queries both runs solved. */
std::pair<double, double> OverBoth(const std::vector<double>& v, const Run& a, const Run& b) {
  std::vector<double> kept;
  for (size_t i = 0; i < v.size(); ++i) {
    if (a.solved[i] && b.solved[i]) kept.push_back(v[i]);
  }
  return {Percentile(kept, 0.5), Percentile(kept, 0.95)};
}

int BothSolved(const Run& a, const Run& b) {
  int n = 0;
  for (size_t i = 0; i < a.solved.size(); ++i) n += a.solved[i] && b.solved[i] ? 1 : 0;
  return n;
}

/**
 * `a` against the reference `b` over the queries both solved: median and p95 of each,
 * planning alone and with simplification, and the ratio of the planning medians a / b.
 */
void PrintPair(const Run& a, const Run& b) {
  const auto [a_plan_med, a_plan_p95] = OverBoth(a.plan_s, a, b);
  const auto [b_plan_med, b_plan_p95] = OverBoth(b.plan_s, a, b);
  const auto [a_total_med, a_total_p95] = OverBoth(a.total_s, a, b);
  const auto [b_total_med, b_total_p95] = OverBoth(b.total_s, a, b);
  std::printf("%s vs %s: %d of %zu queries both solved\n", a.label, b.label, BothSolved(a, b),
              a.solved.size());
  std::printf(
      "  planning median / p95 %.1f / %.1f ms vs %.1f / %.1f ms (medians %.2fx); with "
      "simplification %.1f / %.1f ms vs %.1f / %.1f ms\n",
      1e3 * a_plan_med, 1e3 * a_plan_p95, 1e3 * b_plan_med, 1e3 * b_plan_p95,
      a_plan_med / std::max(1e-9, b_plan_med), 1e3 * a_total_med, 1e3 * a_total_p95,
      1e3 * b_total_med, 1e3 * b_total_p95);
}

/** A grasp-like tool pose above the table: forward, yawed +-45 deg, pitched 0-60 deg down. */
Eigen::Isometry3d RandomGrasp(std::mt19937_64& rng) {
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(u(-0.785, 0.785), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(u(0.0, 1.05), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(0.45, 0.80), u(-0.45, 0.35), u(0.80, 1.00));
  return X;
}

/**
 * The cheap baseline: each link's collision boxes covered by spheres along their longest
 * axis, checked against the table top and the objects' world-aligned bounding boxes (padded).
 * No self collisions, no floor. Links already touching something at home (the base) are left
 * out, as the Bullet checker's home rule does.
 */
class SphereChecker {
 public:
  SphereChecker(const scene::Scene& s, const scene::RobotModel& robot,
                const std::vector<double>& q_home)
      : robot_(&robot), X_WB_(s.robot.X_WB) {
    for (size_t l = 0; l < robot.links().size(); ++l) {
      const auto& link = robot.links()[l];
      for (const auto& g : link.collisions.empty() ? link.visuals : link.collisions) {
        if (!g.mesh) continue;
        const Eigen::AlignedBox3d b = g.mesh->Bounds().cast<double>();
        const Eigen::Vector3d size = b.sizes();
        int axis = 0;
        size.maxCoeff(&axis);
        Eigen::Vector3d cross = size;
        cross[axis] = 0;
        const double r = 0.5 * cross.norm();
        const int k = std::max(1, static_cast<int>(std::ceil(size[axis] / std::max(r, 0.01))));
        for (int i = 0; i < k; ++i) {
          Eigen::Vector3d c = b.center();
          c[axis] = b.min()[axis] + (i + 0.5) * size[axis] / k;
          spheres_.push_back({static_cast<int>(l), g.X_LG * c,
                              std::sqrt(r * r + std::pow(0.5 * size[axis] / k, 2))});
        }
      }
    }
    const scene::Table& t = s.table;
    Eigen::AlignedBox3d top;
    const Eigen::Vector3d c = t.X_WT.translation();
    top.extend(c + Eigen::Vector3d(-0.5 * t.size_m.x(), -0.5 * t.size_m.y(), -t.thickness_m));
    top.extend(c + Eigen::Vector3d(0.5 * t.size_m.x(), 0.5 * t.size_m.y(), 0));
    boxes_.push_back(top);  // the table frame's yaw is 0 in the default scene
    for (const auto& o : s.objects) {
      Eigen::AlignedBox3d box;
      const Eigen::AlignedBox3d b = o.mesh->Bounds().cast<double>();
      for (int i = 0; i < 8; ++i) {
        box.extend(o.X_WO * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
      }
      boxes_.push_back(box);
    }
    // Leave out the spheres that touch something at home.
    const auto X_WL = scene::ForwardKinematics(robot, q_home, X_WB_);
    std::vector<Sphere> kept;
    for (const auto& sp : spheres_) {
      if (!Hits(X_WL[sp.link] * sp.p_L, sp.radius)) kept.push_back(sp);
    }
    spheres_ = kept;
  }

  bool InCollision(const std::vector<double>& q, double padding_m) const {
    const auto X_WL = scene::ForwardKinematics(*robot_, q, X_WB_);
    for (const auto& sp : spheres_) {
      if (Hits(X_WL[sp.link] * sp.p_L, sp.radius + padding_m)) return true;
    }
    return false;
  }

 private:
  struct Sphere {
    int link;
    Eigen::Vector3d p_L;
    double radius;
  };
  bool Hits(const Eigen::Vector3d& p_W, double r) const {
    for (const auto& b : boxes_) {
      if (b.exteriorDistance(p_W) < r) return true;
    }
    return false;
  }
  const scene::RobotModel* robot_;
  Eigen::Isometry3d X_WB_;
  std::vector<Sphere> spheres_;
  std::vector<Eigen::AlignedBox3d> boxes_;
};

}  // namespace

int main(int argc, char** argv) {
  const int queries = argc > 1 ? std::atoi(argv[1]) : 100;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  scene::Scene s = scene::LoadSceneFile(scene::DefaultScenePath());
  const auto robot = scene::LoadPlacedRobot(s.robot);
  const std::vector<double> q_home = scene::InitialJointPositions(robot, s.robot);

  sim::CollisionChecker checker(s, robot, {q_home});
  const planning::JointSpace space = planning::MakeJointSpace(
      robot, {"shoulder_pan_joint", "shoulder_lift_joint", "shoulder_roll_joint",
              "elbow_flex_joint", "forearm_roll_joint", "wrist_flex_joint", "wrist_roll_joint"});
  const planning::ValidityFn valid = [&](const std::vector<double>& qs) {
    thread_local std::vector<double> q;
    q = q_home;
    space.Insert(qs, q);
    return !checker.InCollision(q, 0.01);
  };
  const planning::KinematicChain chain(robot, "torso_lift_link", "gripper_tool_frame");

  // 1. Reachable grasp queries: random poses whose IK has a collision-free solution.
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> goals;
  int sampled = 0;
  std::vector<double> ik_s;
  while (static_cast<int>(goals.size()) < queries && sampled < 100 * queries) {
    ++sampled;
    planning::IkParams ik;
    ik.seed = static_cast<uint64_t>(sampled);
    const auto t0 = Clock::now();
    const auto r =
        planning::SolveIk(chain, RandomGrasp(rng), q_home, ik, s.robot.X_WB,
                          [&](const std::vector<double>& q) { return valid(space.Extract(q)); });
    ik_s.push_back(tandem::SecondsSince(t0));
    if (r.status == planning::IkStatus::kSolved) goals.push_back(space.Extract(r.q));
  }
  std::printf("IK: %zu reachable of %d sampled poses; %.2f ms median, %.2f ms p95 a query\n",
              goals.size(), sampled, 1e3 * Percentile(ik_s, 0.5), 1e3 * Percentile(ik_s, 0.95));

  // 2. Plan from home to each, with each planner (Bullet) and with the sphere baseline.
  const SphereChecker spheres(s, robot, q_home);
  const planning::ValidityFn sphere_valid = [&](const std::vector<double>& qs) {
    thread_local std::vector<double> q;
    q = q_home;
    space.Insert(qs, q);
    return !spheres.InCollision(q, 0.01);
  };
  const std::vector<double> start = space.Extract(q_home);
  std::vector<std::vector<double>> first_path;
  std::vector<Run> runs = {
      {"RRTConnect, Bullet", "RRTConnect", &valid, {}, {}, {}},
      {"RRT, Bullet", "RRT", &valid, {}, {}, {}},
      {"KPIECE1, Bullet", "KPIECE1", &valid, {}, {}, {}},
      {"RRTConnect, spheres (baseline)", "RRTConnect", &sphere_valid, {}, {}, {}}};
  std::printf("each run, all queries (as before: failures counted at the time they took)\n");
  for (Run& run : runs) {
    int solved = 0, invalid_goal = 0;
    long checks = 0;
    for (size_t i = 0; i < goals.size(); ++i) {
      planning::PlanParams params;
      params.planner = run.planner;
      params.timeout_s = 1.0;
      params.seed = i;
      const auto t0 = Clock::now();
      const auto r = planning::PlanJointPath(space, start, goals[i], *run.valid, params);
      run.total_s.push_back(tandem::SecondsSince(t0));
      run.plan_s.push_back(r.planning_time_s);
      run.solved.push_back(r.status == planning::PlanStatus::kSolved);
      checks += r.validity_checks;
      if (r.status == planning::PlanStatus::kSolved) {
        ++solved;
        if (first_path.empty()) first_path = r.path;
      } else if (r.status == planning::PlanStatus::kInvalidGoal) {
        ++invalid_goal;
      }
    }
    std::printf(
        "%-31s %3d of %zu solved (%.1f%%)%s\n", run.label, solved, goals.size(),
        100.0 * solved / std::max<size_t>(1, goals.size()),
        invalid_goal
            ? (", " + std::to_string(invalid_goal) + " goals invalid for this checker").c_str()
            : "");
    std::printf(
        "  all queries: planning median %.1f ms, p95 %.1f ms, max %.1f ms; with "
        "simplification median %.1f ms, p95 %.1f ms; %.0f checks a query\n",
        1e3 * Percentile(run.plan_s, 0.5), 1e3 * Percentile(run.plan_s, 0.95),
        1e3 * Percentile(run.plan_s, 1.0), 1e3 * Percentile(run.total_s, 0.5),
        1e3 * Percentile(run.total_s, 0.95),
        static_cast<double>(checks) / std::max<size_t>(1, goals.size()));
  }
  // Each run against RRTConnect with Bullet, over the queries both solved.
  std::printf("compared over the queries both solved (this run vs RRTConnect, Bullet)\n");
  const Run& reference = runs[0];
  for (size_t k = 1; k < runs.size(); ++k) PrintPair(runs[k], reference);
  const Run& baseline = runs.back();
  const double both_ratio = OverBoth(reference.plan_s, reference, baseline).first /
                            std::max(1e-9, OverBoth(baseline.plan_s, reference, baseline).first);
  const double all_ratio =
      Percentile(reference.plan_s, 0.5) / std::max(1e-9, Percentile(baseline.plan_s, 0.5));
  std::printf(
      "RRTConnect median planning time, Bullet / sphere baseline: %.1fx over the %d queries "
      "both solved (all queries, as before: %.1fx)\n",
      both_ratio, BothSolved(reference, baseline), all_ratio);

  // 3. Collision check cost: at home, and at uniformly random configurations.
  {
    const int n = 20000;
    std::vector<std::vector<double>> qs(n, q_home);
    for (auto& q : qs) {
      for (int j = 0; j < space.size(); ++j) {
        q[space.q_indices[j]] =
            std::uniform_real_distribution<double>(space.lower[j], space.upper[j])(rng);
      }
    }
    int bullet_hits = 0, home_hits = 0, sphere_hits = 0;
    auto t0 = Clock::now();
    for (const auto& q : qs) bullet_hits += checker.InCollision(q, 0.01) ? 1 : 0;
    const double random_us = 1e6 * tandem::SecondsSince(t0) / n;
    t0 = Clock::now();
    for (int i = 0; i < n; ++i) home_hits += checker.InCollision(q_home, 0.01) ? 1 : 0;
    const double home_us = 1e6 * tandem::SecondsSince(t0) / n;
    t0 = Clock::now();
    for (const auto& q : qs) sphere_hits += spheres.InCollision(q, 0.01) ? 1 : 0;
    const double sphere_us = 1e6 * tandem::SecondsSince(t0) / n;
    std::printf(
        "collision check: Bullet %.2f us at random configurations, %.2f us at home; "
        "spheres %.2f us (Bullet / spheres %.1fx); in collision of %d random: Bullet %d, "
        "spheres %d (home: %d of %d)\n",
        random_us, home_us, sphere_us, random_us / std::max(1e-9, sphere_us), n, bullet_hits,
        sphere_hits, home_hits, n);
  }

  // 4. Physics real-time factor: the default scene's objects, the arm following a planned
  // trajectory back and forth, 240 Hz, control ticks of 10 ms.
  {
    sim::SimWorld world(s, robot, q_home);
    auto t0 = Clock::now();
    const double settle = world.Settle(3.0);
    std::printf("settle: %.2f s simulated in %.1f ms\n", settle, 1e3 * tandem::SecondsSince(t0));
    const planning::Trajectory traj = planning::Trajectory::FromPath(space, first_path);
    const double sim_s = 10.0, tick = 0.01;
    t0 = Clock::now();
    std::vector<double> q = q_home;
    for (double t = 0; t < sim_s; t += tick) {
      const double period = 2 * traj.duration_s();
      double phase = std::fmod(t, period);
      if (phase > traj.duration_s()) phase = period - phase;
      space.Insert(traj.Sample(phase).q, q);
      world.SetJointTargets(q);
      world.Step(tick);
    }
    const double wall = tandem::SecondsSince(t0);
    std::printf(
        "physics: %.1f s simulated in %.3f s wall: real-time factor %.1fx "
        "(arm moving, %zu objects)\n",
        sim_s, wall, sim_s / wall, s.objects.size());
  }
  return 0;
}

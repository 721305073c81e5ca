// Joint-space planning in the default scene with the Bullet checker as the validity function
// (wired as the app wires it), the thin-board resolution test, and statuses.
#include "planning/joint_space_planner.h"

#include <gtest/gtest.h>

#include "../test_utilities/default_world.h"
#include "planning/ik.h"
#include "planning/path_check.h"
#include "sim/collision_checker.h"

namespace tandem::planning {
namespace {

using testing::DefaultWorld;

/** Collision-free at `padding_m` with the space's joints set and the others at q_home. */
ValidityFn BulletValidity(sim::CollisionChecker& checker, const JointSpace& space,
                          const std::vector<double>& q_home, double padding_m) {
  return [&checker, space, q_home, padding_m](const std::vector<double>& qs) {
    thread_local std::vector<double> q;
    q = q_home;
    space.Insert(qs, q);
    return !checker.InCollision(q, padding_m);
  };
}

/** A collision-free arm configuration putting the tool at X_WT, by IK from home. */
std::vector<double> GoalFor(const DefaultWorld& w, const JointSpace& space, const ValidityFn& valid,
                            const Eigen::Isometry3d& X_WT) {
  const KinematicChain chain(*w.robot, "torso_lift_link", "gripper_tool_frame");
  IkParams ik;
  ik.timeout_s = 1.0;
  const IkResult r = SolveIk(chain, X_WT, w.q_home, ik, w.scene.robot.X_WB,
                             [&](const std::vector<double>& q) { return valid(space.Extract(q)); });
  EXPECT_EQ(r.status, IkStatus::kSolved);
  return space.Extract(r.q);
}

/**
 * A grasp pose at p_W with the tool's x (out of the gripper) pointing forward and pitched
 * down by `pitch_rad`. (Straight-down grasps above the table need more than the 2 rad of
 * wrist flex this arm has, its shoulder being 6 cm above the table top.)
 */
Eigen::Isometry3d ForwardGrasp(const Eigen::Vector3d& p_W, double pitch_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

/**
 * The arm of the default scene from home to a grasp above the gap between the cup and the can
 * (x 0.63 m, y +-0.1, within reach), checked by Bullet with 1 cm of padding.
 */
struct ArmQuery {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker{w.scene, *w.robot, {w.q_home}};
  JointSpace space = MakeJointSpace(*w.robot, testing::ArmJoints());
  ValidityFn valid = BulletValidity(checker, space, w.q_home, 0.01);
  std::vector<double> start = space.Extract(w.q_home);
  std::vector<double> goal = GoalFor(w, space, valid, ForwardGrasp({0.62, 0.0, 0.86}, 0.5));
};

TEST(JointSpacePlannerTest, PlannedPathIsCollisionFreeWhenDenselyRechecked) {
  ArmQuery a;
  auto& [w, checker, space, valid, start, goal] = a;
  // The recheck asks for no contact at all; planning kept 1 cm, the margin that covers
  // what a discrete motion check can miss between its states.
  const ValidityFn touching_free = BulletValidity(checker, space, w.q_home, 0.0);
  for (const char* planner : {"RRTConnect", "RRT", "PRM", "BITstar"}) {
    PlanParams params;
    params.planner = planner;
    params.timeout_s = 5.0;
    params.seed = 3;
    const PlanResult r = PlanJointPath(space, start, goal, valid, params);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << planner << ": " << r.reason;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), start);
    for (int j = 0; j < space.size(); ++j) EXPECT_NEAR(r.path.back()[j], goal[j], 1e-9);
    // 1 mrad steps: far finer than the planner's 0.5 % (~0.06 rad) motion check.
    const auto violation = DenselyCheck(r.path, touching_free, 1e-3);
    EXPECT_FALSE(violation.has_value())
        << planner << ": segment " << violation->segment << " at " << violation->fraction;
    std::printf("%s: %s (%ld checks)\n", planner, r.reason.c_str(), r.validity_checks);
  }
}

// Issue 10, item 5: a plan depends on its query and seed, not on the plans before it (OMPL's
// process-wide generator no longer feeds the planner's or the simplifier's RNG).
TEST(JointSpacePlannerTest, ThePlansBeforeAQueryDoNotChangeItsPath) {
  ArmQuery a;
  auto& [w, checker, space, valid, start, goal] = a;
  const auto other = GoalFor(w, space, valid, ForwardGrasp({0.60, 0.15, 0.90}, 0.3));
  for (const char* planner : {"RRTConnect", "RRT", "RRTstar"}) {
    SCOPED_TRACE(planner);
    PlanParams params;
    params.planner = planner;
    // Budgets that never bind, even on a loaded machine: a budget that ends the shortcuts
    // early changes the path (the one way time still enters a plan).
    params.timeout_s = 60.0;
    params.simplify_time_s = 60.0;
    params.seed = 11;
    const PlanResult first = PlanJointPath(space, start, goal, valid, params);
    ASSERT_EQ(first.status, PlanStatus::kSolved) << first.reason;
    // Other plans in between, with other seeds, drawing from every RNG a plan has.
    for (uint64_t s = 1; s <= 3; ++s) {
      PlanParams between = params;
      between.seed = 100 + s;
      EXPECT_EQ(PlanJointPath(space, start, other, valid, between).status, PlanStatus::kSolved);
    }
    const PlanResult again = PlanJointPath(space, start, goal, valid, params);
    ASSERT_EQ(again.status, PlanStatus::kSolved) << again.reason;
    EXPECT_EQ(again.path, first.path) << "same query, same seed, another path";
    EXPECT_EQ(again.raw_waypoints, first.raw_waypoints);
    // And the seed matters: another seed samples another tree (RRT-like planners' raw paths
    // differ in length almost surely).
    PlanParams reseeded = params;
    reseeded.seed = 12;
    const PlanResult third = PlanJointPath(space, start, goal, valid, reseeded);
    ASSERT_EQ(third.status, PlanStatus::kSolved) << third.reason;
    EXPECT_NE(third.validity_checks, first.validity_checks);
  }
}

TEST(JointSpacePlannerTest, EndpointsInCollisionAreStatuses) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  const JointSpace space = MakeJointSpace(*w.robot, testing::ArmJoints());
  const ValidityFn valid = BulletValidity(checker, space, w.q_home, 0.0);
  const std::vector<double> home = space.Extract(w.q_home);
  std::vector<double> into_table = {0, 0.15, 0, 0, 0, 0, 0};  // see collision_checker_test
  PlanResult r = PlanJointPath(space, into_table, home, valid);
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
  EXPECT_NE(r.reason.find("start"), std::string::npos);
  r = PlanJointPath(space, home, into_table, valid);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  std::vector<double> beyond = home;
  beyond[1] = 3.0;  // shoulder lift limit is 1.4
  r = PlanJointPath(space, home, beyond, valid);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_NE(r.reason.find("shoulder_lift_joint"), std::string::npos) << r.reason;
  PlanParams bad;
  bad.planner = "Dijkstra";
  EXPECT_THROW(PlanJointPath(space, home, home, valid, bad), std::invalid_argument);
  EXPECT_THROW(PlanJointPath(space, home, {1.0}, valid), std::invalid_argument);
}

TEST(JointSpacePlannerTest, ImpossibleQueryTimesOutWithAReason) {
  // A wall in joint space: joint 0 may not cross 0, start and goal on either side.
  JointSpace space;
  space.names = {"a", "b"};
  space.q_indices = {0, 1};
  space.lower = {-1, -1};
  space.upper = {1, 1};
  space.max_velocity = {1, 1};
  space.max_acceleration = {1, 1};
  const ValidityFn valid = [](const std::vector<double>& q) { return std::abs(q[0]) > 0.1; };
  PlanParams params;
  params.timeout_s = 0.05;
  const PlanResult r = PlanJointPath(space, {-0.5, 0}, {0.5, 0}, valid, params);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_NE(r.reason.find("budget"), std::string::npos) << r.reason;
  EXPECT_GE(r.planning_time_s, 0.05);
  EXPECT_LT(r.planning_time_s, 1.0);
  // A cancelled query returns promptly with its own status.
  const CancelToken cancel = CancelToken::Make();
  cancel.Cancel();
  params.timeout_s = 10;
  EXPECT_EQ(PlanJointPath(space, {-0.5, 0}, {0.5, 0}, valid, params, cancel).status,
            PlanStatus::kCancelled);
}

}  // namespace
}  // namespace tandem::planning

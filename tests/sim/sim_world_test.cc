// Physics: the default scene settles in place; a side grasp of the soup can, executed by
// joint targets, lifts it (paper 000's criterion) with its weight on the wrist sensor; a
// grasp 5 cm to the side does not; toppling and falling are detected.
#include "sim/sim_world.h"

#include <gtest/gtest.h>

#include "../test_utilities/default_world.h"
#include "planning/ik.h"
#include "sim/ground_truth.h"

namespace tandem::sim {
namespace {

using testing::DefaultWorld;

int ObjectIndex(const scene::Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

TEST(SimWorldTest, DefaultSceneSettlesWhereItStands) {
  DefaultWorld w = DefaultWorld::Load();
  SimWorld sim(w.scene, *w.robot, w.q_home);
  const double t = sim.Settle(3.0);
  EXPECT_LT(t, 3.0);  // came to rest
  const auto poses = sim::TrueObjectPoses(sim);
  ASSERT_EQ(poses.size(), w.scene.objects.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto& o = w.scene.objects[i];
    // Within 5 mm of the authored pose (1 mm hull margin, a few mm of settling).
    EXPECT_LT((poses[i].translation() - o.X_WO.translation()).norm(), 0.005) << o.name;
    EXPECT_FALSE(sim.ObjectToppled(static_cast<int>(i))) << o.name;
    EXPECT_FALSE(sim.ObjectFellOffTable(static_cast<int>(i))) << o.name;
    EXPECT_FALSE(sim.ObjectLifted(static_cast<int>(i))) << o.name;
  }
  scene::Scene copy = w.scene;
  sim.ApplyToScene(copy);
  EXPECT_TRUE(copy.objects[0].X_WO.isApprox(poses[0]));
}

/** Drives the tool along a straight line to X_WT_goal in `steps` IK waypoints. */
void MoveTool(SimWorld& sim, const planning::KinematicChain& chain, const Eigen::Isometry3d& X_a,
              const Eigen::Isometry3d& X_b, int steps, std::vector<double>& q) {
  for (int k = 1; k <= steps; ++k) {
    Eigen::Isometry3d X = X_a;
    X.translation() += (X_b.translation() - X_a.translation()) * k / steps;
    const auto r = planning::SolveIk(chain, X, q);
    ASSERT_EQ(r.status, planning::IkStatus::kSolved);
    q = r.q;
    q[chain.model().joints()[*chain.model().FindJoint("gripper_left_finger_joint")].q_index] =
        sim.joint_positions()
            [chain.model().joints()[*chain.model().FindJoint("gripper_left_finger_joint")].q_index];
    sim.SetJointTargets(q);
    sim.Step(0.05);
  }
}

/** Side grasp of the soup can with the tool offset by `dy` (m); returns lifted. */
bool GraspSoupCan(double dy, Wrench* wrench_lifted, Wrench* wrench_before) {
  DefaultWorld w = DefaultWorld::Load();
  const int can = ObjectIndex(w.scene, "soup_can");
  const Eigen::Vector3d p_can = w.scene.objects[can].X_WO.translation();
  const planning::KinematicChain chain(*w.robot, "torso_lift_link", "gripper_tool_frame");
  // Tool x forward, fingers closing along y; 6 cm above the table, at the can's axis.
  Eigen::Isometry3d X_grasp = Eigen::Isometry3d::Identity();
  X_grasp.translation() = p_can + Eigen::Vector3d(0, dy, 0.06);
  Eigen::Isometry3d X_pre = X_grasp;
  X_pre.translation().x() -= 0.12;
  std::vector<double> q = w.q_home;
  scene::SetJointPosition(*w.robot, "gripper_left_finger_joint", 0.045, q);
  const auto pre = planning::SolveIk(chain, X_pre, q);
  EXPECT_EQ(pre.status, planning::IkStatus::kSolved);
  q = pre.q;
  SimWorld sim(w.scene, *w.robot, q);
  sim.SetGripperTarget(0.045);
  sim.Settle(2.0);
  MoveTool(sim, chain, X_pre, X_grasp, 12, q);
  if (wrench_before) *wrench_before = sim.WristWrench();
  sim.SetGripperTarget(0.0);
  sim.Step(1.2);  // 4.5 cm at 5 cm/s, then holding
  Eigen::Isometry3d X_up = X_grasp;
  X_up.translation().z() += 0.12;
  MoveTool(sim, chain, X_grasp, X_up, 12, q);
  sim.Step(0.5);
  if (wrench_lifted) *wrench_lifted = sim.WristWrench();
  // Nothing else disturbed.
  for (int i = 0; i < static_cast<int>(w.scene.objects.size()); ++i) {
    EXPECT_FALSE(sim.ObjectFellOffTable(i)) << w.scene.objects[i].name;
  }
  return sim.ObjectLifted(can);
}

TEST(SimWorldTest, SideGraspLiftsTheSoupCanAndTheWristFeelsItsWeight) {
  Wrench lifted, before;
  EXPECT_TRUE(GraspSoupCan(0.0, &lifted, &before));
  // 0.35 kg: ~3.4 N, downwards in the world; the F/T frame's axes are rotated, so compare
  // magnitudes, and the empty gripper before the grasp reads (almost) nothing.
  EXPECT_NEAR(lifted.force_N.norm(), 0.35 * 9.81, 1.0);
  EXPECT_LT(before.force_N.norm(), 0.5);
}

TEST(SimWorldTest, GraspFiveCentimetresToTheSideFails) {
  EXPECT_FALSE(GraspSoupCan(0.05, nullptr, nullptr));
}

TEST(SimWorldTest, ToppledAndFallenObjectsAreDetected) {
  DefaultWorld w = DefaultWorld::Load();
  scene::Scene s = w.scene;
  // The soup can lying on its side, and the saucer dropped beside the table.
  const int can = ObjectIndex(s, "soup_can"), saucer = ObjectIndex(s, "saucer");
  s.objects[can].X_WO = s.objects[can].X_WO * Eigen::Translation3d(0, 0, 0.04) *
                        Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  s.objects[saucer].X_WO.translation() = Eigen::Vector3d(0.85, 0.9, 0.3);
  SimWorld sim(s, *w.robot, w.q_home);
  sim.Settle(3.0);
  EXPECT_TRUE(sim.ObjectToppled(can));
  EXPECT_FALSE(sim.ObjectFellOffTable(can));
  EXPECT_TRUE(sim.ObjectFellOffTable(saucer));
  EXPECT_LT(sim::TrueObjectPoses(sim)[saucer].translation().z(), 0.05);  // on the floor
}

TEST(SimWorldTest, BadSleepParametersNameTheField) {
  DefaultWorld w = DefaultWorld::Load();
  SimParams p;
  p.sleep_after_s = 0;
  try {
    SimWorld sim(w.scene, *w.robot, w.q_home, p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sleep_after_s"), std::string::npos) << e.what();
  }
}

/** Bullet's own islands and sleeping, the infinite floor: the scene settles as well. */
TEST(SimWorldTest, DefaultSceneSettlesWithBulletsIslandsAndSleeping) {
  DefaultWorld w = DefaultWorld::Load();
  SimParams p;
  p.contact_islands = false;
  p.floor_box = false;
  p.sleep_after_s = 2.0;
  SimWorld sim(w.scene, *w.robot, w.q_home, p);
  EXPECT_LT(sim.Settle(3.0), 3.0);
  const auto poses = sim::TrueObjectPoses(sim);
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_LT((poses[i].translation() - w.scene.objects[i].X_WO.translation()).norm(), 0.005)
        << w.scene.objects[i].name;
  }
}

}  // namespace
}  // namespace tandem::sim

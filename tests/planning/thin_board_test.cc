// OMPL's default motion-check resolution (1 % of the space's extent) lets the fingers pass
// through a 2 cm board; MoveIt's 0.5 % (our default) catches it, and a plan at that
// resolution goes around. The board is placed, from FK, where the coarse checker's states
// straddle it and a fine one lands in it, so the result is deterministic.
#include <gtest/gtest.h>

#include <cmath>

#include "../test_utilities/default_world.h"
#include "planning/joint_space_planner.h"
#include "planning/path_check.h"
#include "sim/collision_checker.h"

namespace tandem::planning {
namespace {

double Extent(const JointSpace& s) {
  double e2 = 0;
  for (int i = 0; i < s.size(); ++i) e2 += (s.upper[i] - s.lower[i]) * (s.upper[i] - s.lower[i]);
  return std::sqrt(e2);
}

TEST(ThinBoardTest, CoarseResolutionTunnelsAndTheFineOneDoesNot) {
  testing::DefaultWorld w = testing::DefaultWorld::Load();
  const JointSpace space = MakeJointSpace(*w.robot, testing::ArmJoints());
  // A sweep of the straight arm (pitched 0.3 rad up) about the shoulder pan joint over
  // 5.9 % of the extent: 6 coarse (1 %) and 12 fine (0.5 %) motion-check steps.
  const double d = 0.059 * Extent(space);
  std::vector<double> start(7, 0.0), goal(7, 0.0);
  start[1] = goal[1] = -0.3;
  start[0] = -0.5 * d;
  goal[0] = 0.5 * d;
  // The board at fine step 5 = halfway between coarse steps 2 and 3, 2 cm thick along the
  // fingers' motion and 6 x 6 cm across, centered on the tool frame.
  std::vector<double> q = w.q_home, q_mid = start;
  q_mid[0] = start[0] + 5.0 / 12.0 * d;
  space.Insert(q_mid, q);
  const Eigen::Isometry3d X_WT = scene::LinkPose(*w.robot, q, "gripper_tool_frame");
  const Eigen::Vector3d radial(X_WT.translation().x(), X_WT.translation().y(), 0);
  const Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ().cross(radial).normalized();
  scene::SceneObject board;
  board.name = "board";
  board.mesh = std::make_shared<const scene::TriMesh>(scene::MakeBox({0.02f, 0.06f, 0.06f}));
  board.X_WO = Eigen::Isometry3d::Identity();
  board.X_WO.linear().col(0) = tangent;
  board.X_WO.linear().col(1) = radial.normalized();
  board.X_WO.linear().col(2) = Eigen::Vector3d::UnitZ();
  board.X_WO.translation() = X_WT.translation();
  scene::Scene s = w.scene;
  s.objects = {board};
  sim::CollisionChecker checker(s, *w.robot, {w.q_home});
  const ValidityFn valid = [&](const std::vector<double>& qs) {
    std::vector<double> full = w.q_home;
    space.Insert(qs, full);
    return !checker.InCollision(full, 0.0);
  };
  ASSERT_TRUE(valid(start));
  ASSERT_TRUE(valid(goal));
  ASSERT_FALSE(valid(q_mid));
  // The straight sweep really hits the board (1 mrad steps) ...
  EXPECT_TRUE(DenselyCheck({start, goal}, valid, 1e-3).has_value());
  // ... the coarse checker passes it, the fine one does not.
  EXPECT_TRUE(MotionValidAtResolution(space, start, goal, valid, 0.01));
  EXPECT_FALSE(MotionValidAtResolution(space, start, goal, valid, 0.005));

  PlanParams params;
  params.timeout_s = 5;
  const PlanResult fine = PlanJointPath(space, start, goal, valid, params);
  ASSERT_EQ(fine.status, PlanStatus::kSolved) << fine.reason;
  EXPECT_FALSE(DenselyCheck(fine.path, valid, 1e-3).has_value());
  params.longest_valid_segment_fraction = 0.01;
  const PlanResult coarse = PlanJointPath(space, start, goal, valid, params);
  ASSERT_EQ(coarse.status, PlanStatus::kSolved) << coarse.reason;
  // Shortcutting at the coarse resolution takes the straight sweep through the board.
  EXPECT_TRUE(DenselyCheck(coarse.path, valid, 1e-3).has_value());
}

}  // namespace
}  // namespace tandem::planning

// Pick-and-place stage planning with the Bullet checker as the validity function (wired as
// the app wires it): pose helpers, straight tool motions that stay on their line with the
// torso still, a grasp approach that ends on the grasp, and parameter checks.
#include "planning/pick_place.h"

#include <gtest/gtest.h>

#include "../test_utilities/default_world.h"
#include "sim/collision_checker.h"

namespace tandem::planning {
namespace {

using testing::DefaultWorld;

StageValidityFn BulletStages(sim::CollisionChecker& checker) {
  // One rule for every mode here: the scene as it stands (no target is being grasped).
  return [&checker](const std::vector<double>& q, ContactMode, double padding_m) {
    return !checker.InCollision(q, padding_m);
  };
}

TEST(PickPlaceTest, PregraspAndPlacePoses) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X_WG.translation() = Eigen::Vector3d(0.6, 0.1, 0.9);  // approach (x of G) straight down
  const Eigen::Isometry3d X_pre = PregraspPose(X_WG, 0.1);
  EXPECT_TRUE(X_pre.translation().isApprox(Eigen::Vector3d(0.6, 0.1, 1.0), 1e-12));
  EXPECT_TRUE(X_pre.linear().isApprox(X_WG.linear()));
  // The object hangs 5 cm below the tool; placing it at (0.5, -0.2) on a 0.75 m table.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = X_WG.translation() - Eigen::Vector3d(0, 0, 0.05);
  const Eigen::Isometry3d X_GO = X_WG.inverse() * X_WO;
  const Eigen::Isometry3d X_place = PlacePose({0.5, -0.2, 0.75}, X_WO, X_GO, 0.01);
  EXPECT_TRUE((X_place * X_GO).translation().isApprox(Eigen::Vector3d(0.5, -0.2, 0.76), 1e-12));
  EXPECT_TRUE(X_place.linear().isApprox(X_WG.linear()));
}

TEST(PickPlaceTest, StraightMotionsStayOnTheirLineWithTheTorsoStill) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  PickPlacePlanner planner(*w.robot, w.scene.robot.X_WB);
  const StageValidityFn valid = BulletStages(checker);
  const Eigen::Vector3d d(0.05, 0.0, -0.08);
  const StagePlan plan =
      planner.PlanLinear(PickStage::kLift, w.q_home, d, ContactMode::kFree, valid);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  EXPECT_EQ(plan.method, "cartesian");
  const Eigen::Isometry3d X0 = planner.ToolPose(w.q_home);
  std::vector<double> q = w.q_home;
  for (const auto& qs : plan.path) {
    planner.space().Insert(qs, q);
    const Eigen::Vector3d p = planner.ToolPose(q).translation() - X0.translation();
    // Within 1 mm of the line (IK tolerance 0.1 mm), orientation kept within 0.01 rad.
    EXPECT_LT((p - p.dot(d.normalized()) * d.normalized()).norm(), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(planner.ToolPose(q).linear().transpose() * X0.linear()).angle(),
              0.01);
    EXPECT_EQ(qs[0], plan.path.front()[0]);  // torso_lift_joint
  }
  EXPECT_TRUE((planner.ToolPose(plan.q_end).translation() - X0.translation()).isApprox(d, 1e-3));
  EXPECT_GT(plan.trajectory.duration_s(), 0.0);
}

TEST(PickPlaceTest, GraspApproachEndsOnTheGraspFromItsPregrasp) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  PickPlacePlanner planner(*w.robot, w.scene.robot.X_WB);
  const StageValidityFn valid = BulletStages(checker);
  // Forward, pitched 0.5 rad down, above the gap between the cup and the can.
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X_WG.translation() = Eigen::Vector3d(0.62, 0.0, 0.86);
  const GraspApproachPlan plan = planner.PlanGraspApproach(w.q_home, X_WG, valid);
  ASSERT_TRUE(plan.ok()) << plan.approach.reason << " / " << plan.pregrasp.reason;
  EXPECT_EQ(plan.pregrasp.path.front(), planner.space().Extract(w.q_home));
  EXPECT_EQ(plan.pregrasp.path.back(), plan.approach.path.front());
  const Eigen::Isometry3d X_end = planner.ToolPose(plan.approach.q_end);
  EXPECT_LT((X_end.translation() - X_WG.translation()).norm(), 1e-3);
  std::vector<double> q_pre = w.q_home;
  planner.space().Insert(plan.approach.path.front(), q_pre);
  EXPECT_LT((planner.ToolPose(q_pre).translation() - PregraspPose(X_WG, 0.1).translation()).norm(),
            1e-3);
  EXPECT_TRUE(plan.lift.ok());
}

TEST(PickPlaceTest, BadParametersAreRejectedByName) {
  DefaultWorld w = DefaultWorld::Load();
  PickPlaceParams p;
  p.approach_offset_m = 0;
  try {
    PickPlacePlanner planner(*w.robot, w.scene.robot.X_WB, p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("approach_offset_m"), std::string::npos) << e.what();
  }
  p = {};
  p.arm_joints = {"shoulder_pan_joint"};  // the chain moves more than that
  EXPECT_THROW(PickPlacePlanner(*w.robot, w.scene.robot.X_WB, p), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::planning

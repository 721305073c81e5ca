// The Doro's 6-DOF Kinova Jaco (issue 14, item 1): its IK solves poses it can take and reports,
// honestly, an orientation it cannot: kUnreachable with the residuals of the best configuration
// it found, residuals that the configuration's own forward kinematics confirms.
#include <gtest/gtest.h>

#include <cmath>

#include "planning/ik.h"
#include "planning/kinematic_chain.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "scene/world.h"

namespace tandem::planning {
namespace {

struct Jaco {
  scene::Scene scene =
      scene::LoadSceneFile(scene::DefaultScenePath().parent_path() / "doro_rows.json");
  scene::RobotModel robot = scene::LoadPlacedRobot(scene.robot);
  std::vector<double> q_home = scene::InitialJointPositions(robot, scene.robot);
  KinematicChain chain{robot, "base_link", "gripper_tool_frame"};
  Eigen::Isometry3d Tool(const std::vector<double>& q) const {
    return scene::LinkPose(robot, q, "gripper_tool_frame", scene.robot.X_WB);
  }
};

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

TEST(JacoIk, SolvesAPoseItCanTake) {
  const Jaco j;
  EXPECT_EQ(j.chain.num_variables(), 6) << "the Jaco's six joints, nothing else";
  // A tool pose in front of the robot over the table, pointing forward and down.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.6, -0.15, 0.95);
  const IkResult r = SolveIk(j.chain, X, j.q_home, {}, j.scene.robot.X_WB);
  ASSERT_EQ(r.status, IkStatus::kSolved) << r.position_error_m << " m, " << r.rotation_error_rad;
  const Eigen::Isometry3d got = j.Tool(r.q);
  EXPECT_LT((got.translation() - X.translation()).norm(), 1e-3);
  EXPECT_LT(AngleBetween(got.linear(), X.linear()), 1e-2);
}

TEST(JacoIk, ReportsAnOrientationItCannotTakeWithItsTrueResiduals) {
  const Jaco j;
  // Near the edge of its reach, straight ahead of the shoulder: the hand can point away from
  // the robot there, but not back at it (the tool's x towards the body).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.95, -0.14, 0.80);
  const IkResult r = SolveIk(j.chain, X, j.q_home, {}, j.scene.robot.X_WB);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_TRUE(r.position_error_m > 1e-3 || r.rotation_error_rad > 1e-2)
      << "an unreachable pose has a residual";
  // The residuals are the best configuration's own: no faked solution.
  ASSERT_EQ(r.q.size(), j.q_home.size());
  const Eigen::Isometry3d got = j.Tool(r.q);
  EXPECT_NEAR((got.translation() - X.translation()).norm(), r.position_error_m, 1e-4);
  EXPECT_NEAR(AngleBetween(got.linear(), X.linear()), r.rotation_error_rad, 1e-4);
  // The same position with the hand pointing away from the robot is reachable.
  Eigen::Isometry3d away = X;
  away.linear().setIdentity();
  away.translation().x() = 0.85;
  EXPECT_EQ(SolveIk(j.chain, away, j.q_home, {}, j.scene.robot.X_WB).status, IkStatus::kSolved);
}

}  // namespace
}  // namespace tandem::planning

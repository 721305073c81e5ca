// Collision queries: the home pose is free, arm-into-table and arm-into-torso are caught,
// padding grows the robot, disabled pairs are the adjacent and home-contact ones.
#include "sim/collision_checker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "../test_utilities/default_world.h"

namespace tandem::sim {
namespace {

using testing::DefaultWorld;

bool HasPair(const CollisionReport& r, const std::string& a, const std::string& b) {
  return std::any_of(r.pairs.begin(), r.pairs.end(), [&](const CollisionPair& p) {
    return (p.a == a && p.b == b) || (p.a == b && p.b == a);
  });
}

bool HasDisabled(const std::vector<std::pair<std::string, std::string>>& pairs,
                 const std::string& a, const std::string& b) {
  return std::any_of(pairs.begin(), pairs.end(), [&](const auto& p) {
    return (p.first == a && p.second == b) || (p.first == b && p.second == a);
  });
}

TEST(CollisionCheckerTest, HomePoseIsFreeAndAdjacentPairsAreDisabled) {
  DefaultWorld w = DefaultWorld::Load();
  CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  CollisionReport report;
  EXPECT_FALSE(checker.InCollision(w.q_home, 0.0, &report));
  EXPECT_TRUE(report.pairs.empty()) << report.pairs.front().a << " - " << report.pairs.front().b;
  const auto disabled = checker.DisabledPairs();
  EXPECT_TRUE(HasDisabled(disabled, "upper_arm_link", "elbow_flex_link"));
  // Through the geometry-less wrist_ft_frame, the palm is adjacent to the wrist roll link.
  EXPECT_TRUE(HasDisabled(disabled, "wrist_roll_link", "gripper_palm_link"));
  // The closed fingers touch each other at home (q = 0): disabled automatically.
  EXPECT_TRUE(HasDisabled(disabled, "gripper_left_finger_link", "gripper_right_finger_link"));
  // The wheels stand on the floor.
  EXPECT_TRUE(HasDisabled(disabled, "base_link", "floor"));
  // A non-adjacent pair that is apart at home stays checked.
  EXPECT_FALSE(HasDisabled(disabled, "forearm_link", "base_link"));
  EXPECT_FALSE(HasDisabled(disabled, "gripper_palm_link", "table"));
}

TEST(CollisionCheckerTest, ArmReachingDownIntoTheTableCollides) {
  DefaultWorld w = DefaultWorld::Load();
  CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  // Arm straight forward (pan 0), pitched down 0.15 rad: the tool ends 0.83 m out at
  // z = 0.70, inside the table top (0.71-0.75 m high, from x = 0.45 m).
  std::vector<double> q = w.q_home;
  for (const auto& j : testing::ArmJoints()) scene::SetJointPosition(*w.robot, j, 0.0, q);
  scene::SetJointPosition(*w.robot, "shoulder_lift_joint", 0.15, q);
  const Eigen::Vector3d p_WT = scene::LinkPose(*w.robot, q, "gripper_tool_frame").translation();
  ASSERT_GT(p_WT.x(), 0.45);
  ASSERT_LT(p_WT.z(), 0.72);
  CollisionReport report;
  EXPECT_TRUE(checker.InCollision(q, 0.0, &report));
  EXPECT_TRUE(HasPair(report, "gripper_palm_link", "table"));
  EXPECT_TRUE(HasPair(report, "forearm_link", "table"));
  for (const auto& p : report.pairs) EXPECT_LT(p.distance_m, 0.0) << p.a << " - " << p.b;
  // Pitched up 0.3 rad the arm passes 10+ cm above the objects: free, but a 30 cm padding
  // reaches the objects below.
  scene::SetJointPosition(*w.robot, "shoulder_lift_joint", -0.3, q);
  EXPECT_FALSE(checker.InCollision(q, 0.0));
  EXPECT_TRUE(checker.InCollision(q, 0.3));
}

TEST(CollisionCheckerTest, SelfCollisionOfForearmWithTorsoIsFound) {
  DefaultWorld w = DefaultWorld::Load();
  CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  std::vector<double> q = w.q_home;
  for (const auto& j : testing::ArmJoints()) scene::SetJointPosition(*w.robot, j, 0.0, q);
  // Pan the straight arm back through the torso column.
  scene::SetJointPosition(*w.robot, "shoulder_pan_joint", 2.2, q);
  CollisionReport report;
  EXPECT_TRUE(checker.InCollision(q, 0.0, &report));
  bool self = false;
  for (const auto& p : report.pairs) self |= p.a == "torso_lift_link" || p.b == "torso_lift_link";
  EXPECT_TRUE(self);
}

TEST(CollisionCheckerTest, DisabledAndMovedObjectsAreHonoured) {
  DefaultWorld w = DefaultWorld::Load();
  CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  const auto X_WG = scene::LinkPose(*w.robot, w.q_home, "gripper_tool_frame");
  // Put the soup can (index 2) right at the gripper: a collision with it alone.
  checker.SetObjectPose(2, X_WG * Eigen::Translation3d(0, 0, -0.05));
  CollisionReport report;
  EXPECT_TRUE(checker.InCollision(w.q_home, 0.0, &report));
  EXPECT_TRUE(std::any_of(report.pairs.begin(), report.pairs.end(), [](const CollisionPair& p) {
    return p.b == "soup_can" || p.a == "soup_can";
  }));
  checker.SetObjectEnabled(2, false);
  EXPECT_FALSE(checker.InCollision(w.q_home, 0.0));
  checker.SetObjectEnabled(2, true);
  EXPECT_TRUE(checker.InCollision(w.q_home, 0.0));
  checker.SetObjectPose(2, w.scene.objects[2].X_WO);
  EXPECT_FALSE(checker.InCollision(w.q_home, 0.0));
}

}  // namespace
}  // namespace tandem::sim

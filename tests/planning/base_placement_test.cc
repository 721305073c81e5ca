// Base placement, base paths and head aiming on tandem_mm in the default scene, the Bullet
// checker as the validity function (wired as the app wires it): the back row is out of the
// arm's reach from where the base stands and a placement near the table reaches it, a base
// path is collision free when densely re-checked, a drive into the table stops at its last
// free state, turns go the short way, and the head's camera looks at what it is asked to.
#include "planning/base_placement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../test_utilities/default_world.h"
#include "scene/kinematics.h"
#include "sim/collision_checker.h"

namespace tandem::planning {
namespace {

using testing::DefaultWorld;

StageValidityFn BulletStages(sim::CollisionChecker& checker) {
  // The target object is disabled in the checker by the tests that grasp, so one rule fits
  // every mode here.
  return [&checker](const std::vector<double>& q, ContactMode, double padding_m) {
    return !checker.InCollision(q, padding_m);
  };
}

/** Grasps from above at the top of object i (approach -z, closing axis at 8 headings). */
std::vector<Eigen::Isometry3d> TopGrasps(const scene::Scene& scene, int i) {
  const auto& o = scene.objects[i];
  float top = 0;
  for (const auto& p : o.mesh->positions) top = std::max(top, p.z());
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 8;
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d(0, 0, -1);
    R.col(1) = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    R.col(2) = R.col(0).cross(R.col(1));
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = R;
    X_WG.translation() = o.X_WO.translation() + Eigen::Vector3d(0, 0, top - 0.02);
    out.push_back(X_WG);
  }
  return out;
}

int Find(const scene::Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

/** Re-checks a base path (space order) every 5 mm / 0.01 rad with the drive padding. */
bool DenselyFree(const BasePlanner& planner, const std::vector<double>& q0,
                 const std::vector<std::vector<double>>& path, sim::CollisionChecker& checker) {
  std::vector<double> q = q0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const auto& a = path[i];
    const auto& b = path[i + 1];
    const double n = std::ceil(
        std::max(std::hypot(b[0] - a[0], b[1] - a[1]) / 0.005, std::abs(b[2] - a[2]) / 0.01));
    for (int k = 0; k <= n; ++k) {
      const double t = n > 0 ? k / n : 1.0;
      planner.SetPose(
          {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])}, q);
      // 1 mm below the planning padding: the planner's samples are 1 cm apart.
      if (checker.InCollision(q, planner.params().drive_padding_m - 0.001)) return false;
    }
  }
  return true;
}

TEST(BasePlacementTest, CandidatesStandOutsideTheNearEdgesFacingTheObject) {
  DefaultWorld w = DefaultWorld::Load();
  BasePlanner planner(*w.robot, w.scene.robot.X_WB);
  const int bowl = Find(w.scene, "wood_bowl");  // table center row, x 0.85 m
  ASSERT_GE(bowl, 0);
  const Eigen::Vector3d p_WO = w.scene.objects[bowl].X_WO.translation();
  const BasePose home = planner.Pose(w.q_home);
  const auto cands = planner.Candidates(w.scene.table, p_WO, home);
  ASSERT_FALSE(cands.empty());
  // The table is 0.8 m deep (x 0.45 .. 1.25) and 1.2 m wide; the bowl 0.4 m from the near
  // and far edges and 0.48 m from the right one (max_edge_distance 0.7 m), 0.72 m from the left.
  const double x0 = 0.45, x1 = 1.25, y0 = -0.6, y1 = 0.6;
  bool near_edge = false, right_edge = false;
  for (const BasePose& c : cands) {
    const bool outside = c.x_m < x0 || c.x_m > x1 || c.y_m < y0 || c.y_m > y1;
    EXPECT_TRUE(outside) << c.x_m << " " << c.y_m;
    EXPECT_FALSE(c.y_m > y1) << "left edge is too far from the bowl";
    near_edge = near_edge || c.x_m < x0;
    right_edge = right_edge || c.y_m < y0;
    // Heading at the object, within the yaw offsets.
    const double heading = std::atan2(p_WO.y() - c.y_m, p_WO.x() - c.x_m);
    EXPECT_LE(std::abs(WrapAngle(c.theta_rad - heading)), 0.3 + 1e-9);
  }
  EXPECT_TRUE(near_edge);
  EXPECT_TRUE(right_edge);
  for (size_t i = 1; i < cands.size(); ++i) {
    EXPECT_LE(planner.TravelCost(home, cands[i - 1]), planner.TravelCost(home, cands[i]) + 1e-12);
  }
  // The cheapest is on the near edge, straight ahead.
  EXPECT_LT(cands.front().x_m, x0);
}

TEST(BasePlacementTest, BackRowIsOutOfReachFromHomeAndReachedFromThePlacementFound) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  const StageValidityFn valid = BulletStages(checker);
  BasePlanner planner(*w.robot, w.scene.robot.X_WB);
  PickPlacePlanner arm(*w.robot, w.scene.robot.X_WB);
  for (const char* name : {"wood_bowl", "white_bowl", "coffee_creamer"}) {
    SCOPED_TRACE(name);
    const int i = Find(w.scene, name);
    ASSERT_GE(i, 0);
    checker.SetObjectEnabled(i, false);
    const auto grasps = TopGrasps(w.scene, i);
    EXPECT_EQ(planner.CountReachable(w.q_home, grasps, valid), 0);
    const BasePlacement placement = planner.FindPlacement(
        w.q_home, w.scene.table, w.scene.objects[i].X_WO.translation(), grasps, valid);
    std::printf(
        "%-15s %s at (%.3f %.3f %.3f) reaches %d, %d candidates, %d scored, %.0f ms, "
        "path %s (%zu waypoints, %d checks)\n",
        name, BasePlacementStatusName(placement.status), placement.pose.x_m, placement.pose.y_m,
        placement.pose.theta_rad, placement.grasps_reachable, placement.candidates,
        placement.scored, 1e3 * placement.time_s, placement.path.method.c_str(),
        placement.path.path.size(), placement.path.checks);
    ASSERT_TRUE(placement.ok()) << placement.reason;
    EXPECT_GE(placement.grasps_reachable, 1);
    EXPECT_GT(placement.pose.x_m, 0.05);  // it drove towards the table
    ASSERT_TRUE(placement.path.ok());
    EXPECT_GT(placement.path.trajectory.duration_s(), 0.0);
    const auto& end = placement.path.path.back();
    EXPECT_NEAR(end[0], placement.pose.x_m, 1e-12);
    EXPECT_NEAR(end[1], placement.pose.y_m, 1e-12);
    EXPECT_NEAR(WrapAngle(end[2] - placement.pose.theta_rad), 0.0, 1e-12);
    EXPECT_TRUE(DenselyFree(planner, w.q_home, placement.path.path, checker));
    // From there the pick planner (its own IK and OMPL) gets the hand to a pre-grasp.
    std::vector<double> q = w.q_home;
    planner.SetPose(placement.pose, q);
    bool planned = false;
    for (const auto& X_WG : grasps) {
      const StagePlan pre = arm.PlanToPose(PickStage::kPregrasp, q, PregraspPose(X_WG, 0.10),
                                           ContactMode::kFree, valid);
      planned = planned || pre.ok();
      if (planned) break;
    }
    EXPECT_TRUE(planned);
    checker.SetObjectEnabled(i, true);
  }
}

TEST(BasePlacementTest, FrontRowObjectKeepsTheBaseWhereItStands) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  const int can = Find(w.scene, "soup_can");  // front row, x 0.63 m
  checker.SetObjectEnabled(can, false);
  BasePlanner planner(*w.robot, w.scene.robot.X_WB);
  const BasePlacement placement =
      planner.FindPlacement(w.q_home, w.scene.table, w.scene.objects[can].X_WO.translation(),
                            TopGrasps(w.scene, can), BulletStages(checker));
  ASSERT_TRUE(placement.ok()) << placement.reason;
  const BasePose home = planner.Pose(w.q_home);
  EXPECT_EQ(placement.scored, 1);
  EXPECT_DOUBLE_EQ(placement.pose.x_m, home.x_m);
  EXPECT_DOUBLE_EQ(placement.pose.y_m, home.y_m);
  EXPECT_DOUBLE_EQ(placement.pose.theta_rad, home.theta_rad);
  EXPECT_DOUBLE_EQ(placement.path.trajectory.duration_s(), 0.0);
}

TEST(BasePlacementTest, DriveIntoTheTableIsBlockedAtItsLastFreeState) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  BasePlanner planner(*w.robot, w.scene.robot.X_WB);
  const BasePath path = planner.PlanPath(w.q_home, {0.9, 0.0, 0.0}, BulletStages(checker));
  EXPECT_EQ(path.status, BasePathStatus::kBlocked);
  EXPECT_NE(path.reason.find("collides"), std::string::npos) << path.reason;
  ASSERT_EQ(path.path.size(), 2u);  // start and the stop, on the straight line
  const auto& stop = path.path.back();
  EXPECT_GT(stop[0], 0.05);
  EXPECT_LT(stop[0], 0.9);
  EXPECT_DOUBLE_EQ(stop[1], 0.0);
  EXPECT_GT(path.free_fraction, 0.0);
  EXPECT_LT(path.free_fraction, 1.0);
  // The stop is free with the padding, the state one check step on is not.
  std::vector<double> q = w.q_home;
  planner.SetPose({stop[0], stop[1], stop[2]}, q);
  EXPECT_FALSE(checker.InCollision(q, planner.params().drive_padding_m));
  ASSERT_FALSE(path.q_blocked.empty());
  EXPECT_TRUE(checker.InCollision(path.q_blocked, planner.params().drive_padding_m));
  EXPECT_LE(planner.Pose(path.q_blocked).x_m - stop[0], planner.params().check_step_m + 1e-9);
  EXPECT_GT(path.trajectory.duration_s(), 0.0);
  EXPECT_TRUE(DenselyFree(planner, w.q_home, path.path, checker));
}

TEST(BasePlacementTest, FreePathsAreDenselyFreeAndTurnTheShortWay) {
  DefaultWorld w = DefaultWorld::Load();
  sim::CollisionChecker checker(w.scene, *w.robot, {w.q_home});
  BasePlanner planner(*w.robot, w.scene.robot.X_WB);
  std::vector<double> q0 = w.q_home;
  planner.SetPose({-0.3, 0.2, 3.0}, q0);
  ASSERT_FALSE(checker.InCollision(q0, 0.02));
  const BasePath path = planner.PlanPath(q0, {0.1, -0.4, -3.0}, BulletStages(checker));
  ASSERT_TRUE(path.ok()) << path.reason;
  EXPECT_FALSE(path.method.empty());
  // -3.0 is 0.28 rad on from 3.0 through pi, not 6 rad back.
  EXPECT_NEAR(path.path.back()[2], 3.0 + (2 * M_PI - 6.0), 1e-9);
  EXPECT_NEAR(WrapAngle(path.path.back()[2]), -3.0, 1e-9);
  EXPECT_TRUE(DenselyFree(planner, q0, path.path, checker));
  // The trajectory runs the path, rest to rest, within the base's velocity limits.
  const auto& traj = path.trajectory;
  ASSERT_GT(traj.duration_s(), 0.0);
  for (const auto& p : traj.SampleUniform(0.05)) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(p.qdot[j]),
                planner.params().speed_scale * planner.space().max_velocity[j] + 1e-9);
    }
  }
  EXPECT_NEAR(traj.Sample(traj.duration_s()).q[0], 0.1, 1e-12);
}

TEST(BasePlacementTest, HeadLooksAtTablePointsWithinLimits) {
  DefaultWorld w = DefaultWorld::Load();
  const std::string cam = w.scene.robot.camera_frame;
  const auto X_WB = w.scene.robot.X_WB;
  for (const auto& o : w.scene.objects) {
    SCOPED_TRACE(o.name);
    const Eigen::Vector3d p_W = o.X_WO.translation();
    const HeadAim aim = HeadAnglesToLookAt(*w.robot, w.q_home, X_WB, cam, p_W);
    ASSERT_TRUE(aim.ok()) << aim.reason;
    // Round trip through forward kinematics: the optical axis (+z) passes through the point.
    std::vector<double> q = w.q_home;
    scene::SetJointPosition(*w.robot, "head_pan_joint", aim.pan_rad, q);
    scene::SetJointPosition(*w.robot, "head_tilt_joint", aim.tilt_rad, q);
    const Eigen::Isometry3d X_WC = scene::LinkPose(*w.robot, q, cam, X_WB);
    const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
    EXPECT_GT(p_C.z(), 0.3);
    EXPECT_LT(std::hypot(p_C.x(), p_C.y()) / p_C.z(), 1e-3);
    EXPECT_LE(aim.error_rad, 1e-3);
    EXPECT_GT(aim.tilt_rad, 0.0);  // looking down at the table
  }
  // After the base turns, the same point needs the pan to turn back.
  std::vector<double> q = w.q_home;
  scene::SetJointPosition(*w.robot, "base_theta_joint", 0.5, q);
  const Eigen::Vector3d p_W(0.85, 0.0, 0.75);
  const HeadAim a0 = HeadAnglesToLookAt(*w.robot, w.q_home, X_WB, cam, p_W);
  const HeadAim a1 = HeadAnglesToLookAt(*w.robot, q, X_WB, cam, p_W);
  ASSERT_TRUE(a0.ok() && a1.ok());
  EXPECT_NEAR(a1.pan_rad - a0.pan_rad, -0.5, 0.1);  // the head sits 10 cm off the base axis
}

TEST(BasePlacementTest, HeadAimBeyondLimitsIsClampedAndBadInputThrows) {
  DefaultWorld w = DefaultWorld::Load();
  const std::string cam = w.scene.robot.camera_frame;
  const auto X_WB = w.scene.robot.X_WB;
  // Straight above the head: tilt would have to go far below its lower limit (-0.6 rad).
  const HeadAim up = HeadAnglesToLookAt(*w.robot, w.q_home, X_WB, cam, {0.3, 0.0, 4.0});
  EXPECT_EQ(up.status, HeadAimStatus::kOutOfLimits);
  EXPECT_NE(up.reason.find("head_tilt_joint"), std::string::npos) << up.reason;
  EXPECT_NEAR(up.tilt_rad, -0.6, 1e-12);
  EXPECT_GT(up.error_rad, 0.1);
  EXPECT_THROW(HeadAnglesToLookAt(*w.robot, w.q_home, X_WB, "no_such_link", {1, 0, 0}),
               std::invalid_argument);
  HeadAimParams bad;
  bad.pan_joint = "base_x_joint";  // prismatic
  EXPECT_THROW(HeadAnglesToLookAt(*w.robot, w.q_home, X_WB, cam, {1, 0, 0}, bad),
               std::invalid_argument);
  BasePlacementParams p;
  p.drive_padding_m = -1;
  try {
    BasePlanner planner(*w.robot, X_WB, p);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drive_padding_m"), std::string::npos) << e.what();
  }
  p = {};
  p.base_joints = {"base_y_joint", "base_x_joint", "base_theta_joint"};
  EXPECT_THROW(BasePlanner(*w.robot, X_WB, p), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::planning

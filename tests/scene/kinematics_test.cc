// Forward kinematics: the Panda against hand-computed products, and our robots' frames.
#include "scene/kinematics.h"

#include <gtest/gtest.h>

namespace tandem::scene {
namespace {
namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

const fs::path kRobots = fs::path(TANDEM_SHARED_DATA_DIR) / "robots-example-robot-data";
const fs::path kOurRobots = fs::path(TANDEM_SOURCE_DIR) / "robots";
constexpr double kTol = 1e-9;  // metres / radians-ish; both sides are double products
constexpr double kHalfPi = M_PI / 2;

Isometry3d T(double x, double y, double z) { return Isometry3d(Eigen::Translation3d(x, y, z)); }
Isometry3d Rx(double a) { return Isometry3d(Eigen::AngleAxisd(a, Vector3d::UnitX())); }
Isometry3d Ry(double a) { return Isometry3d(Eigen::AngleAxisd(a, Vector3d::UnitY())); }
Isometry3d Rz(double a) { return Isometry3d(Eigen::AngleAxisd(a, Vector3d::UnitZ())); }

RobotModel LoadPanda() {
  RobotLoadOptions o;
  o.resolver.MapPackage("example-robot-data", kRobots);
  return RobotModel::LoadUrdfFile(kRobots / "robots/panda_description/urdf/panda.urdf", o);
}

/**
 * The Panda's flange (panda_link8) and its TCP, written out from panda.urdf's joint origins
 * (xyz, rpy) as products of elementary transforms: each joint is T(xyz) R(rpy) Rz(q_i).
 */
struct PandaByHand {
  Isometry3d link8, tcp, left_finger;
};
PandaByHand HandComputedPanda(const std::array<double, 7>& q, double finger) {
  const Isometry3d X_01 = T(0, 0, 0.333) * Rz(q[0]);
  const Isometry3d X_12 = Rx(-kHalfPi) * Rz(q[1]);
  const Isometry3d X_23 = T(0, -0.316, 0) * Rx(kHalfPi) * Rz(q[2]);
  const Isometry3d X_34 = T(0.0825, 0, 0) * Rx(kHalfPi) * Rz(q[3]);
  const Isometry3d X_45 = T(-0.0825, 0.384, 0) * Rx(-kHalfPi) * Rz(q[4]);
  const Isometry3d X_56 = Rx(kHalfPi) * Rz(q[5]);
  const Isometry3d X_67 = T(0.088, 0, 0) * Rx(kHalfPi) * Rz(q[6]);
  const Isometry3d X_78 = T(0, 0, 0.107);
  const Isometry3d X_8H = Rz(-M_PI / 4);  // panda_hand_joint
  const Isometry3d link8 = X_01 * X_12 * X_23 * X_34 * X_45 * X_56 * X_67 * X_78;
  const Isometry3d hand = link8 * X_8H;
  return {link8, hand * T(0, 0, 0.1034), hand * T(0, 0, 0.0584) * T(0, finger, 0)};
}

std::vector<double> PandaQ(const RobotModel& m, const std::array<double, 7>& arm, double finger) {
  std::vector<double> q(m.num_positions(), 0.0);
  for (int i = 0; i < 7; ++i) SetJointPosition(m, "panda_joint" + std::to_string(i + 1), arm[i], q);
  SetJointPosition(m, "panda_finger_joint1", finger, q);
  return q;
}

void ExpectPose(const Isometry3d& actual, const Isometry3d& expected, double tol) {
  EXPECT_LT((actual.translation() - expected.translation()).norm(), tol)
      << actual.translation().transpose() << " vs " << expected.translation().transpose();
  EXPECT_LT((actual.linear() - expected.linear()).norm(), tol);
}

TEST(KinematicsTest, PandaAtZeroMatchesHandComputation) {
  const RobotModel m = LoadPanda();
  const std::array<double, 7> zero{};
  const PandaByHand hand = HandComputedPanda(zero, 0.0);
  const std::vector<double> q = PandaQ(m, zero, 0.0);
  ExpectPose(LinkPose(m, q, "panda_link8"), hand.link8, kTol);
  ExpectPose(LinkPose(m, q, "panda_hand_tcp"), hand.tcp, kTol);
  // Summing the offsets by hand: x = 0.0825 - 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 - 0.107,
  // with the flange pointing down.
  EXPECT_NEAR(hand.link8.translation().x(), 0.088, kTol);
  EXPECT_NEAR(hand.link8.translation().y(), 0.0, kTol);
  EXPECT_NEAR(hand.link8.translation().z(), 0.926, kTol);
  EXPECT_NEAR(hand.link8.linear().col(2).z(), -1.0, kTol);
}

TEST(KinematicsTest, PandaAtANonTrivialConfigurationMatchesHandComputation) {
  const RobotModel m = LoadPanda();
  const std::array<double, 7> arm{0.3, -0.5, 0.2, -1.8, 0.4, 1.6, -0.7};
  const PandaByHand hand = HandComputedPanda(arm, 0.025);
  const std::vector<double> q = PandaQ(m, arm, 0.025);
  const std::vector<Isometry3d> X_WL = ForwardKinematics(m, q);
  ExpectPose(X_WL[*m.FindLink("panda_link8")], hand.link8, kTol);
  ExpectPose(X_WL[*m.FindLink("panda_hand_tcp")], hand.tcp, kTol);
  ExpectPose(X_WL[*m.FindLink("panda_leftfinger")], hand.left_finger, kTol);
  // The right finger mimics the left along -y.
  const PandaByHand mirrored = HandComputedPanda(arm, -0.025);
  ExpectPose(X_WL[*m.FindLink("panda_rightfinger")], mirrored.left_finger, kTol);
  // A base pose multiplies from the left.
  const Isometry3d X_WB = T(1, 2, 0.5) * Rz(0.7);
  ExpectPose(LinkPose(m, q, "panda_link8", X_WB), X_WB * hand.link8, kTol);
}

TEST(KinematicsTest, BadInputsThrow) {
  const RobotModel m = LoadPanda();
  std::vector<double> q(m.num_positions(), 0.0);
  EXPECT_THROW(ForwardKinematics(m, std::vector<double>(3, 0.0)), std::invalid_argument);
  EXPECT_THROW(LinkPose(m, q, "no_such_link"), std::invalid_argument);
  EXPECT_THROW(SetJointPosition(m, "no_such_joint", 0, q), std::invalid_argument);
  EXPECT_THROW(SetJointPosition(m, "panda_finger_joint2", 0, q), std::invalid_argument);  // mimic
  EXPECT_THROW(SetJointPosition(m, "panda_joint8", 0, q), std::invalid_argument);         // fixed
}

RobotModel LoadOurs(const std::string& rel) {
  RobotLoadOptions o;
  o.resolver.AddSearchPath(kOurRobots);
  return RobotModel::LoadUrdfFile(kOurRobots / rel, o);
}

TEST(KinematicsTest, HeadCameraOpticalFrameLooksForwardAndDown) {
  const RobotModel m = LoadOurs("tandem_mm/urdf/tandem_mm.urdf");
  std::vector<double> q(m.num_positions(), 0.0);
  // At zero: z (optical axis) along the robot's x, x right (-y), y down (-z).
  Isometry3d X_WO = LinkPose(m, q, "head_camera_optical_frame");
  EXPECT_LT((X_WO.linear().col(2) - Vector3d::UnitX()).norm(), 1e-6);
  EXPECT_LT((X_WO.linear().col(0) + Vector3d::UnitY()).norm(), 1e-6);
  EXPECT_LT((X_WO.linear().col(1) + Vector3d::UnitZ()).norm(), 1e-6);
  EXPECT_GT(X_WO.translation().z(), 1.3);
  EXPECT_LT(X_WO.translation().z(), 1.5);
  // Tilting down by 45 deg and panning left by 0.3 rad turns the optical axis accordingly.
  SetJointPosition(m, "head_tilt_joint", M_PI / 4, q);
  SetJointPosition(m, "head_pan_joint", 0.3, q);
  X_WO = LinkPose(m, q, "head_camera_optical_frame");
  const Eigen::Matrix3d R_WC = (Rz(0.3) * Ry(M_PI / 4)).linear();
  EXPECT_LT((X_WO.linear().col(2) - R_WC.col(0)).norm(), 1e-6);
  EXPECT_LT((X_WO.linear().col(0) + R_WC.col(1)).norm(), 1e-6);
  EXPECT_LT(X_WO.linear().col(2).z(), -0.7);  // looking down
  // The torso lifts the camera by exactly its travel.
  const double z0 = X_WO.translation().z();
  SetJointPosition(m, "torso_lift_joint", 0.2, q);
  EXPECT_NEAR(LinkPose(m, q, "head_camera_optical_frame").translation().z() - z0, 0.2, 1e-12);
}

TEST(KinematicsTest, ArmReachAndGripperFrames) {
  const RobotModel m = LoadOurs("tandem_mm/urdf/tandem_mm.urdf");
  std::vector<double> q(m.num_positions(), 0.0);
  const Isometry3d X_WS = LinkPose(m, q, "shoulder_pan_link");
  const Isometry3d X_WT = LinkPose(m, q, "gripper_tool_frame");
  const Isometry3d X_WF = LinkPose(m, q, "wrist_ft_frame");
  // Straight arm along x: 0.10 + 0.32 + 0.28 + 0.03 (F/T) + 0.10 (tool) = 0.83 m.
  EXPECT_NEAR((X_WT.translation() - X_WS.translation()).norm(), 0.83, 1e-9);
  EXPECT_NEAR((X_WT.translation() - X_WF.translation()).norm(), 0.10, 1e-9);
  // Opening the gripper moves the fingers apart symmetrically by the joint value each.
  SetJointPosition(m, "gripper_left_finger_joint", 0.04, q);
  const Vector3d l = LinkPose(m, q, "gripper_left_finger_link").translation();
  const Vector3d r = LinkPose(m, q, "gripper_right_finger_link").translation();
  EXPECT_NEAR((l - r).norm(), 0.08, 1e-9);
  // The fixed arm's camera looks down at the workspace in front of the stand.
  const RobotModel arm = LoadOurs("tandem_arm/urdf/tandem_arm.urdf");
  const Isometry3d X_WC =
      LinkPose(arm, std::vector<double>(arm.num_positions(), 0.0), "camera_optical_frame");
  const Vector3d z = X_WC.linear().col(2);
  const double t = (0.75 - X_WC.translation().z()) / z.z();  // ray to a 0.75 m table top
  const Vector3d hit = X_WC.translation() + t * z;
  EXPECT_GT(hit.x(), 0.3);
  EXPECT_LT(hit.x(), 0.7);
  EXPECT_NEAR(hit.y(), 0.0, 1e-9);
}

}  // namespace
}  // namespace tandem::scene

// The gripper against static bodies (SimParams::support_stiffness_N_per_m): fingertips pressed
// into the table push back with stiffness * depth on the wrist sensor and nothing when clear
// of it; a scene's bin is static boxes an object falls into; SetObjectPose resets an object.
#include <gtest/gtest.h>

#include <filesystem>

#include "planning/ik.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "sim/ground_truth.h"
#include "sim/sim_world.h"

namespace tandem::sim {
namespace {

constexpr double kTop_m = 0.60;

struct Arm {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q_home;
};

/** arm_table without its objects, the table top at kTop_m (where the arm reaches palm-down). */
Arm LoadArm() {
  Arm a;
  a.scene =
      scene::LoadSceneFile(std::filesystem::path(TANDEM_SOURCE_DIR) / "scenes" / "arm_table.json");
  a.scene.table.height_m = kTop_m;
  a.scene.table.X_WT.translation().z() = kTop_m;
  a.scene.objects.clear();
  a.robot = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(a.scene.robot));
  a.q_home = scene::InitialJointPositions(*a.robot, a.scene.robot);
  return a;
}

/** Joint positions with the open hand palm-down, its fingertips `height_m` above the table. */
std::vector<double> PalmDown(const Arm& a, double height_m) {
  const planning::KinematicChain chain(*a.robot, "base_link", "gripper_tool_frame");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // x down, y along world y
  X.translation() =
      Eigen::Vector3d(0.55, 0.0, kTop_m + height_m + 0.005);  // tool 5 mm inside the tips
  planning::IkParams p;
  p.num_seeds = 100;
  p.timeout_s = 2;
  const auto r = planning::SolveIk(chain, X, a.q_home, p);
  EXPECT_EQ(r.status, planning::IkStatus::kSolved);
  std::vector<double> q = r.q;
  scene::SetJointPosition(*a.robot, "gripper_left_finger_joint", 0.045, q);
  return q;
}

TEST(SupportContactTest, FingertipsPressedIntoTheTablePushBackWithStiffnessTimesDepth) {
  const Arm a = LoadArm();
  SimParams params;
  for (const double depth : {0.0, 0.001, 0.002}) {
    SCOPED_TRACE(depth);
    const std::vector<double> q = PalmDown(a, depth > 0 ? -depth : 0.01);
    SimWorld sim(a.scene, *a.robot, q, params);
    sim.SetJointTargets(q);
    sim.Step(1.0 / 60);
    // Two fingertips, each a box penetrating by `depth` plus its hull's 1 mm collision margin
    // (the robot's hulls are that much larger than their geometry, in all contacts).
    const double expected = depth > 0 ? 2 * params.support_stiffness_N_per_m * (depth + 0.001) : 0;
    EXPECT_NEAR(sim.support_force_N(), expected, 0.1 * expected + 1e-9);
    EXPECT_NEAR(sim.left_finger_support_N(), 0.5 * expected, 0.1 * expected + 1e-9);
    EXPECT_NEAR(sim.right_finger_support_N(), 0.5 * expected, 0.1 * expected + 1e-9);
    // On the wrist sensor: the table pushes the hand up (world z).
    const Eigen::Isometry3d X_WF =
        scene::LinkPose(*a.robot, sim.joint_positions(), params.wrist_ft_link, a.scene.robot.X_WB);
    const Eigen::Vector3d F_W = X_WF.linear() * sim.WristWrench().force_N;
    EXPECT_NEAR(F_W.z(), expected, 0.1 * expected + 1e-9);
    EXPECT_NEAR(F_W.head<2>().norm(), 0.0, 0.1 * expected + 1e-9);
  }
}

TEST(SupportContactTest, AnObjectDroppedOverTheBinLandsInIt) {
  Arm a = LoadArm();
  scene::Bin bin;
  bin.p_W = {0.42, -0.22, kTop_m};
  bin.size_m = {0.20, 0.20, 0.06};
  a.scene.bin = bin;
  scene::TriMesh mesh = scene::MakeBox({0.05f, 0.05f, 0.05f});
  for (auto& p : mesh.positions) p.z() += 0.025f;
  scene::SceneObject o;
  o.name = "box";
  o.mesh = std::make_shared<const scene::TriMesh>(std::move(mesh));
  o.mass_kg = 0.2;
  o.X_WO = Eigen::Translation3d(0.42, -0.22, kTop_m + 0.2) * Eigen::Isometry3d::Identity();
  a.scene.objects = {o};
  SimWorld sim(a.scene, *a.robot, a.q_home);
  sim.Settle(3.0);
  const Eigen::Vector3d p = sim::TrueObjectPoses(sim)[0].translation();
  EXPECT_TRUE(bin.Contains(p)) << p.transpose();
  EXPECT_NEAR(p.z(), kTop_m + bin.wall_m, 0.003);  // on the bin's floor
  // Reset: back above the table, at rest; it falls onto the table, not into the bin.
  const Eigen::Isometry3d X =
      Eigen::Translation3d(0.6, 0.2, kTop_m) * Eigen::Isometry3d::Identity();
  sim.SetObjectPose(0, X);
  EXPECT_TRUE(sim::TrueObjectPoses(sim)[0].isApprox(X, 1e-6));
  sim.Settle(2.0);
  EXPECT_LT((sim::TrueObjectPoses(sim)[0].translation() - X.translation()).norm(), 0.005);
  EXPECT_FALSE(bin.Contains(sim::TrueObjectPoses(sim)[0].translation()));
}

}  // namespace
}  // namespace tandem::sim

#include "render/draw_list.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scene/kinematics.h"

namespace tandem::render {
namespace {

/** World-frame z range of an item's mesh (its corners under X_WM). */
std::pair<double, double> ZRange(const DrawItem& item) {
  double lo = 1e9, hi = -1e9;
  for (const Eigen::Vector3f& p : item.mesh->positions) {
    const double z = (item.X_WM * p.cast<double>()).z();
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  return {lo, hi};
}

scene::Scene TwoObjectScene() {
  scene::Scene world;
  world.table.height_m = 0.75;
  world.table.thickness_m = 0.04;
  world.table.X_WT = Eigen::Translation3d(1.0, 0.0, 0.75);
  world.table.label = 9;
  const auto mesh = std::make_shared<const scene::TriMesh>(scene::MakeBox({0.1f, 0.1f, 0.1f}));
  scene::SceneObject a;
  a.mesh = mesh;
  a.rgba = {1, 0, 0, 0.5f};  // opaque material: alpha forced to 1
  a.label = 1;
  scene::SceneObject b = a;
  b.material = scene::Material::kTranslucent;
  b.rgba.w() = 1.0f;
  b.label = 2;
  scene::SceneObject c = a;
  c.material = scene::Material::kTextured;  // but the mesh has no texture
  c.label = 3;
  scene::SceneObject no_mesh;
  no_mesh.label = 4;
  world.objects = {a, b, c, no_mesh};
  return world;
}

TEST(DrawListTest, FloorTableAndObjects) {
  const scene::Scene world = TwoObjectScene();
  DrawListOptions options;
  options.translucent_alpha = 0.25f;
  const std::vector<DrawItem> items = BuildSceneDrawList(world, nullptr, nullptr, options);
  ASSERT_EQ(items.size(), 1u + 5u + 3u);
  // Floor: top surface at z = 0, label 0.
  EXPECT_NEAR(ZRange(items[0]).second, 0.0, 1e-6);
  EXPECT_EQ(items[0].label, 0);
  // Table top: top surface at the table height; legs from the floor to its underside.
  EXPECT_NEAR(ZRange(items[1]).second, 0.75, 1e-6);
  EXPECT_NEAR(ZRange(items[1]).first, 0.71, 1e-6);
  for (int leg = 2; leg < 6; ++leg) {
    EXPECT_NEAR(ZRange(items[leg]).first, 0.0, 1e-6);
    EXPECT_NEAR(ZRange(items[leg]).second, 0.71, 1e-6);
    EXPECT_EQ(items[leg].label, 9);
    EXPECT_LT(std::abs(items[leg].X_WM.translation().x() - 1.0), 0.6);
  }
  EXPECT_EQ(items[6].label, 1);
  EXPECT_FLOAT_EQ(items[6].rgba.w(), 1.0f);
  EXPECT_EQ(items[7].label, 2);
  EXPECT_FLOAT_EQ(items[7].rgba.w(), 0.25f);
  EXPECT_EQ(items[8].label, 3);
  EXPECT_FALSE(items[8].textured);
}

TEST(DrawListTest, CachedGeometryIsReusedAndPartsCanBeLeftOut) {
  const scene::Scene world = TwoObjectScene();
  const SceneGeometry geometry = BuildSceneGeometry(world);
  const std::vector<DrawItem> items = BuildSceneDrawList(world, nullptr, nullptr, {}, &geometry);
  EXPECT_EQ(items[0].mesh, geometry.floor);
  EXPECT_EQ(items[1].mesh, geometry.table_top);
  EXPECT_EQ(items[2].mesh, geometry.table_leg);
  DrawListOptions objects_only;
  objects_only.include_floor = false;
  objects_only.include_table = false;
  EXPECT_EQ(BuildSceneDrawList(world, nullptr, nullptr, objects_only).size(), 3u);
}

TEST(DrawListTest, RejectsBadSizesAndMissingLinkPoses) {
  scene::Scene world = TwoObjectScene();
  const scene::RobotModel robot;  // no links
  EXPECT_THROW(BuildSceneDrawList(world, &robot, nullptr), std::invalid_argument);
  const std::vector<Eigen::Isometry3d> one_pose(1, Eigen::Isometry3d::Identity());
  EXPECT_THROW(BuildSceneDrawList(world, &robot, &one_pose), std::invalid_argument);
  const std::vector<Eigen::Isometry3d> no_poses;
  EXPECT_EQ(BuildSceneDrawList(world, &robot, &no_poses).size(), 9u);
  world.table.thickness_m = -0.01;
  try {
    BuildSceneGeometry(world);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("table.thickness_m"), std::string::npos) << e.what();
  }
}

constexpr const char* kTwoLinkUrdf = R"(<?xml version="1.0"?>
<robot name="two_link">
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></visual>
  </link>
  <link name="arm">
    <visual>
      <origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>)";

TEST(DrawListTest, RobotVisualsAtLinkPosesTimesVisualOrigins) {
  const scene::RobotModel robot = scene::RobotModel::LoadUrdfString(kTwoLinkUrdf, ".");
  const std::vector<double> q = {M_PI / 2};
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(1.0, 0.0, 0.0));
  const std::vector<Eigen::Isometry3d> X_WL = scene::ForwardKinematics(robot, q, X_WB);
  DrawListOptions options;
  options.include_floor = options.include_table = options.include_objects = false;
  options.robot_label = 42;
  const std::vector<DrawItem> items = BuildSceneDrawList(TwoObjectScene(), &robot, &X_WL, options);
  ASSERT_EQ(items.size(), 2u);
  // The arm's box center: 0.25 m along the arm's x, turned 90 degrees about z at z = 0.1 m.
  const DrawItem& arm = items[1];
  EXPECT_TRUE(arm.X_WM.translation().isApprox(Eigen::Vector3d(1.0, 0.25, 0.1), 1e-9))
      << arm.X_WM.translation().transpose();
  EXPECT_EQ(arm.label, 42);
  EXPECT_FLOAT_EQ(arm.rgba.x(), 1.0f);
  EXPECT_FLOAT_EQ(arm.rgba.y(), 0.0f);
  EXPECT_NEAR(ZRange(items[0]).first, 0.0, 1e-6);  // base box from z = 0 to 0.1
}

}  // namespace
}  // namespace tandem::render

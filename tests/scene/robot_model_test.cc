// URDF loading: the real robots of ../shared/data, our own robots, inline fixtures, errors.
#include "scene/robot_model.h"

#include <gtest/gtest.h>

#include <fstream>

namespace tandem::scene {
namespace {
namespace fs = std::filesystem;

const fs::path kRobots = fs::path(TANDEM_SHARED_DATA_DIR) / "robots-example-robot-data";
const fs::path kOurRobots = fs::path(TANDEM_SOURCE_DIR) / "robots";

RobotLoadOptions ExampleRobotData() {
  RobotLoadOptions o;
  o.resolver.MapPackage("example-robot-data", kRobots);
  o.strict_meshes = true;  // every mesh must load
  return o;
}

struct RealRobot {
  const char* name;
  const char* urdf;
  size_t links, joints;
  int positions;
};

class RealRobotTest : public ::testing::TestWithParam<RealRobot> {};

TEST_P(RealRobotTest, LoadsWithAllMeshes) {
  const RealRobot& r = GetParam();
  MeshCache cache;
  const RobotModel m = RobotModel::LoadUrdfFile(kRobots / r.urdf, ExampleRobotData(), &cache);
  EXPECT_EQ(m.links().size(), r.links);
  EXPECT_EQ(m.joints().size(), r.joints);
  EXPECT_EQ(m.num_positions(), r.positions);
  size_t mesh_visuals = 0;
  for (const Link& l : m.links()) {
    for (const auto& v : l.visuals) {
      ASSERT_NE(v.mesh, nullptr);
      mesh_visuals += v.source.find("package://") == 0;
    }
  }
  EXPECT_GT(mesh_visuals, 5u);
  EXPECT_GT(m.TotalVisualTriangles(), 1000u);
  for (const auto& w : m.warnings()) ADD_FAILURE() << "unexpected warning: " << w;
  // Parents first: every joint's parent link has its pose before the child's.
  for (const Joint& j : m.joints()) EXPECT_LT(j.parent_link, j.child_link);
  std::vector<int> seen;
  for (int j : m.PositionJoints()) seen.push_back(j);
  EXPECT_EQ(static_cast<int>(seen.size()), r.positions);
}

// Counts from the URDFs (PROVENANCE.md; PR2: 30 movable joints of which 10 mimic).
INSTANTIATE_TEST_SUITE_P(
    ExampleRobotData, RealRobotTest,
    ::testing::Values(RealRobot{"panda", "robots/panda_description/urdf/panda.urdf", 13, 12, 8},
                      RealRobot{"ur5", "robots/ur_description/urdf/ur5_robot.urdf", 11, 10, 6},
                      RealRobot{"pr2", "robots/pr2_description/urdf/pr2.urdf", 82, 81, 20},
                      RealRobot{"jaco", "robots/kinova_description/robots/kinova.urdf", 13, 12, 6}),
    [](const ::testing::TestParamInfo<RealRobot>& info) { return std::string(info.param.name); });

constexpr char kTwoLinks[] = R"(<?xml version="1.0"?>
<robot name="two">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry><material name="red"/></visual>
    <inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="arm">
    <visual><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.02" length="0.5"/></geometry>
      <material name="green"><color rgba="0 1 0 0.5"/></material></visual>
    <visual><origin xyz="0 0 0.5"/><geometry><sphere radius="0.03"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.05" rpy="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="2" effort="10" velocity="1.5"/>
  </joint>
</robot>)";

TEST(RobotModelTest, InlineTwoLinkRobot) {
  const RobotModel m = RobotModel::LoadUrdfString(kTwoLinks, "/");
  EXPECT_EQ(m.name(), "two");
  ASSERT_EQ(m.links().size(), 2u);
  EXPECT_EQ(m.links()[0].name, "base");
  EXPECT_EQ(m.num_positions(), 1);
  const Joint& j = m.joints()[0];
  EXPECT_EQ(j.type, JointType::kRevolute);
  EXPECT_EQ(j.q_index, 0);
  EXPECT_DOUBLE_EQ(j.lower, -1);
  EXPECT_DOUBLE_EQ(j.upper, 2);
  EXPECT_DOUBLE_EQ(j.velocity_limit, 1.5);
  EXPECT_TRUE(j.axis_J.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(j.X_PJ.translation().z(), 0.05, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(j.X_PJ.linear()).angle(), 0.5, 1e-12);
  // Named material at robot level, inline material, default grey.
  EXPECT_TRUE(m.links()[0].visuals[0].rgba.isApprox(Eigen::Vector4f(1, 0, 0, 1)));
  ASSERT_EQ(m.links()[1].visuals.size(), 2u);
  EXPECT_TRUE(m.links()[1].visuals[0].rgba.isApprox(Eigen::Vector4f(0, 1, 0, 0.5f)));
  EXPECT_EQ(m.links()[1].visuals[0].source, "cylinder");
  EXPECT_NEAR(m.links()[1].visuals[0].mesh->Bounds().sizes().z(), 0.5f, 1e-6f);
  EXPECT_EQ(m.links()[1].visuals[1].source, "sphere");
  EXPECT_DOUBLE_EQ(m.links()[0].mass_kg, 2);
  // The arm has visuals but no inertia: one warning naming it.
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("link 'arm'"), std::string::npos) << m.warnings()[0];
  EXPECT_NE(m.warnings()[0].find("inertial"), std::string::npos) << m.warnings()[0];
  EXPECT_EQ(m.DefaultPositions(), std::vector<double>{0.0});
}

std::string ErrorOf(const std::string& xml, const std::string& file_name) {
  const fs::path p = fs::temp_directory_path() / file_name;
  std::ofstream(p) << xml;
  try {
    RobotModel::LoadUrdfFile(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(RobotModelTest, BrokenUrdfErrorsNameFileElementAndProblem) {
  const std::string bad_parent = ErrorOf(
      Replace(kTwoLinks, R"(<parent link="base"/>)", R"(<parent link="foo"/>)"), "bad_parent.urdf");
  EXPECT_NE(bad_parent.find("bad_parent.urdf"), std::string::npos) << bad_parent;
  EXPECT_NE(bad_parent.find("joint 'shoulder': parent link 'foo' not found"), std::string::npos)
      << bad_parent;

  const std::string no_limit =
      ErrorOf(Replace(kTwoLinks, R"(<limit lower="-1" upper="2" effort="10" velocity="1.5"/>)", ""),
              "no_limit.urdf");
  EXPECT_NE(no_limit.find("joint 'shoulder': <limit> is missing"), std::string::npos) << no_limit;

  const std::string bad_number =
      ErrorOf(Replace(kTwoLinks, R"(size="0.2 0.2 0.1")", R"(size="0.2 0.2")"), "bad_box.urdf");
  EXPECT_NE(bad_number.find("link 'base': <box> attribute 'size'"), std::string::npos)
      << bad_number;

  const std::string bad_xml = ErrorOf(Replace(kTwoLinks, "</joint>", "</jiont>"), "bad_xml.urdf");
  EXPECT_NE(bad_xml.find("bad_xml.urdf:"), std::string::npos) << bad_xml;
  EXPECT_NE(bad_xml.find("XML error"), std::string::npos) << bad_xml;

  const std::string bad_type =
      ErrorOf(Replace(kTwoLinks, R"(type="revolute")", R"(type="hinge")"), "bad_type.urdf");
  EXPECT_NE(bad_type.find("type 'hinge' is unknown"), std::string::npos) << bad_type;

  const std::string missing = ErrorOf("", "never_written_dir/x.urdf");
  EXPECT_NE(missing.find("x.urdf"), std::string::npos) << missing;
}

TEST(RobotModelTest, MissingMeshIsAWarningUnlessStrict) {
  const std::string xml =
      Replace(kTwoLinks, R"(<box size="0.2 0.2 0.1"/>)", R"(<mesh filename="meshes/none.stl"/>)");
  const RobotModel m = RobotModel::LoadUrdfString(xml, "/tmp");
  EXPECT_TRUE(m.links()[0].visuals.empty());
  bool named = false;
  for (const auto& w : m.warnings()) named |= w.find("none.stl") != std::string::npos;
  EXPECT_TRUE(named);
  RobotLoadOptions strict;
  strict.strict_meshes = true;
  EXPECT_THROW(RobotModel::LoadUrdfString(xml, "/tmp", strict), std::runtime_error);
}

TEST(RobotModelTest, FloatingJointIsHeldFixedWithAWarning) {
  const std::string xml =
      Replace(Replace(kTwoLinks, R"(type="revolute")", R"(type="floating")"),
              R"(<limit lower="-1" upper="2" effort="10" velocity="1.5"/>)", "");
  const RobotModel m = RobotModel::LoadUrdfString(xml, "/");
  EXPECT_EQ(m.num_positions(), 0);
  bool warned = false;
  for (const auto& w : m.warnings()) warned |= w.find("floating") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(RobotModelTest, OurMobileManipulator) {
  MeshCache cache;
  RobotLoadOptions o;
  o.resolver.AddSearchPath(kOurRobots);
  o.strict_meshes = true;
  const RobotModel m =
      RobotModel::LoadUrdfFile(kOurRobots / "tandem_mm/urdf/tandem_mm.urdf", o, &cache);
  for (const auto& w : m.warnings()) ADD_FAILURE() << w;
  // base x, y, theta; torso; head pan, tilt; 7 arm joints; one finger (the other mimics it).
  EXPECT_EQ(m.num_positions(), 14);
  for (const char* name :
       {"world_link", "base_link", "torso_lift_link", "head_camera_optical_frame", "wrist_ft_frame",
        "gripper_tool_frame", "head_sensor_link"}) {
    EXPECT_TRUE(m.FindLink(name)) << name;
  }
  const Joint& torso = m.joints()[*m.FindJoint("torso_lift_joint")];
  EXPECT_EQ(torso.type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(torso.upper, 0.3);
  const Joint& right = m.joints()[*m.FindJoint("gripper_right_finger_joint")];
  EXPECT_EQ(right.mimic_joint, *m.FindJoint("gripper_left_finger_joint"));
  EXPECT_EQ(right.q_index, -1);
  EXPECT_LT(m.TotalVisualTriangles(), 20000u);
  // Our two hand-made meshes come through package:// (the palm STL is in millimetres).
  const Link& palm = m.links()[*m.FindLink("gripper_palm_link")];
  ASSERT_EQ(palm.visuals.size(), 1u);
  EXPECT_NEAR(palm.visuals[0].mesh->Bounds().sizes().x(), 0.05f, 1e-5f);
  EXPECT_NEAR(palm.visuals[0].mesh->Bounds().sizes().y(), 0.09f, 1e-5f);
  for (const Link& l : m.links()) {
    if (!l.visuals.empty()) {
      EXPECT_TRUE(l.has_inertia) << l.name;
    }
  }
}

TEST(RobotModelTest, OurFixedArm) {
  RobotLoadOptions o;
  o.resolver.AddSearchPath(kOurRobots);
  o.strict_meshes = true;
  const RobotModel m = RobotModel::LoadUrdfFile(kOurRobots / "tandem_arm/urdf/tandem_arm.urdf", o);
  for (const auto& w : m.warnings()) ADD_FAILURE() << w;
  EXPECT_EQ(m.num_positions(), 8);
  EXPECT_TRUE(m.FindLink("camera_optical_frame"));
  EXPECT_TRUE(m.FindLink("wrist_ft_frame"));
  EXPECT_LT(m.TotalVisualTriangles(), 20000u);
}

}  // namespace
}  // namespace tandem::scene

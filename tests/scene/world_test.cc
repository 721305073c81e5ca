// Scene files: the shipped scenes load, objects stand on the table, errors name the field.
#include "scene/world.h"

#include <gtest/gtest.h>

#include "scene/kinematics.h"
#include "scene/scene_robot.h"

namespace tandem::scene {
namespace {
namespace fs = std::filesystem;

const fs::path kScenes = fs::path(TANDEM_SOURCE_DIR) / "scenes";

/** World-frame bounds of an object's mesh. */
Eigen::AlignedBox3d WorldBounds(const SceneObject& o) {
  Eigen::AlignedBox3d b;
  for (const auto& p : o.mesh->positions) b.extend(o.X_WO * p.cast<double>());
  return b;
}

TEST(WorldTest, DefaultSceneLoadsWithObjectsStandingOnTheTable) {
  const Scene s = LoadSceneFile(DefaultScenePath());
  EXPECT_EQ(s.name, "default");
  EXPECT_DOUBLE_EQ(s.table.height_m, 0.75);
  ASSERT_GE(s.objects.size(), 6u);
  ASSERT_LE(s.objects.size(), 8u);
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& o = s.objects[i];
    EXPECT_EQ(o.label, i + 1);
    const Eigen::AlignedBox3d b = WorldBounds(o);
    EXPECT_NEAR(b.min().z(), s.table.height_m, 1e-3) << o.name;  // stands on the top, within 1 mm
    // Inside the table top.
    const Eigen::Vector3d c = s.table.X_WT.inverse() * b.center();
    EXPECT_LT(std::abs(c.x()), s.table.size_m.x() / 2) << o.name;
    EXPECT_LT(std::abs(c.y()), s.table.size_m.y() / 2) << o.name;
    for (size_t j = 0; j < i; ++j) {
      const Eigen::AlignedBox3d a = WorldBounds(s.objects[j]);
      const bool apart = a.max().x() < b.min().x() || b.max().x() < a.min().x() ||
                         a.max().y() < b.min().y() || b.max().y() < a.min().y();
      EXPECT_TRUE(apart) << o.name << " overlaps " << s.objects[j].name;
    }
  }
  EXPECT_EQ(s.table.label, s.objects.size() + 1);
  EXPECT_TRUE(fs::exists(s.robot.urdf));
  EXPECT_EQ(s.robot.camera_frame, "head_camera_optical_frame");
  EXPECT_EQ(s.objects[1].name, "coffee_cup");
  EXPECT_EQ(s.objects[0].material, Material::kTranslucent);  // the red glass
}

TEST(WorldTest, DefaultCameraSeesTheTableTop) {
  const Scene s = LoadSceneFile(DefaultScenePath());
  RobotLoadOptions o;
  for (const auto& p : s.robot.package_paths) o.resolver.AddSearchPath(p);
  const RobotModel robot = RobotModel::LoadUrdfFile(s.robot.urdf, o);
  std::vector<double> q = robot.DefaultPositions();
  for (const auto& [joint, value] : s.robot.joint_positions)
    SetJointPosition(robot, joint, value, q);
  const Eigen::Isometry3d X_WC = LinkPose(robot, q, s.robot.camera_frame, s.robot.X_WB);
  const Eigen::Vector3d z = X_WC.linear().col(2);
  EXPECT_LT(z.z(), -0.6);  // tilted down 40-50 deg
  EXPECT_GT(z.z(), -0.8);
  const double t = (s.table.height_m - X_WC.translation().z()) / z.z();
  const Eigen::Vector3d hit = s.table.X_WT.inverse() * (X_WC.translation() + t * z);
  EXPECT_LT(std::abs(hit.x()), s.table.size_m.x() / 2);
  EXPECT_LT(std::abs(hit.y()), s.table.size_m.y() / 2);
}

TEST(WorldTest, DefaultRobotIsClearOfTheTable) {
  const Scene s = LoadSceneFile(DefaultScenePath());
  RobotLoadOptions o;
  for (const auto& p : s.robot.package_paths) o.resolver.AddSearchPath(p);
  const RobotModel robot = RobotModel::LoadUrdfFile(s.robot.urdf, o);
  std::vector<double> q = robot.DefaultPositions();
  for (const auto& [joint, value] : s.robot.joint_positions)
    SetJointPosition(robot, joint, value, q);
  const std::vector<Eigen::Isometry3d> X_WL = ForwardKinematics(robot, q, s.robot.X_WB);
  // Every link frame (the arm is tucked at the robot's side) is off the table's footprint,
  // with a 5 cm margin.
  for (size_t i = 0; i < X_WL.size(); ++i) {
    const Eigen::Vector3d p_T = s.table.X_WT.inverse() * X_WL[i].translation();
    const bool over = std::abs(p_T.x()) < s.table.size_m.x() / 2 + 0.05 &&
                      std::abs(p_T.y()) < s.table.size_m.y() / 2 + 0.05;
    EXPECT_FALSE(over) << robot.links()[i].name << " at " << X_WL[i].translation().transpose();
  }
}

TEST(WorldTest, OtherShippedScenesLoad) {
  MeshCache cache;
  const Scene rows = LoadSceneFile(kScenes / "rows.json", &cache);
  EXPECT_EQ(rows.objects.size(), 8u);
  const Scene arm = LoadSceneFile(kScenes / "arm_table.json", &cache);
  EXPECT_EQ(arm.robot.camera_frame, "camera_optical_frame");
  EXPECT_EQ(arm.objects[0].name, "coffee_cup");  // derived from the mesh
  const Scene ycb = LoadSceneFile(kScenes / "ycb.json", &cache);
  ASSERT_EQ(ycb.objects.size(), 6u);
  for (const auto& o : ycb.objects) {
    EXPECT_NEAR(WorldBounds(o).min().z(), 0.75, 1e-3) << o.name;
    EXPECT_GT(o.mesh->triangle_count(), 10000u);
  }
  EXPECT_EQ(ycb.objects.back().material, Material::kTextured);  // the banana has its texture
}

constexpr char kBase[] = R"({
  "name": "t",
  "table": {"size_m": [0.8, 1.2], "height_m": 0.7, "pose": {"xy": [1, 0], "yaw_deg": 90}},
  "objects": [
    {"name": "a", "mesh": "builtin:soup_can", "on_table": {"xy": [0.1, 0.2], "yaw_deg": 30}},
    {"name": "b", "mesh": "builtin:juice_box", "pose": {"xyz": [1, 0.2, 0.7], "rpy_deg": [0, 0, 45]},
     "mass_kg": 0.3, "rgba": [0.1, 0.2, 0.3, 1], "scale": [1, 1, 2]},
    {"name": "c", "mesh": "builtin:wine_glass", "on_table": {"xy": [-0.2, -0.3]}}
  ],
  "robot": {"urdf": "../robots/tandem_arm/urdf/tandem_arm.urdf", "package_paths": ["../robots"],
            "base_pose": {"xyz": [0.1, 0, 0], "yaw_deg": 10},
            "joints": {"elbow_flex_joint": -1.0}, "camera_frame": "camera_optical_frame"}
})";

std::string ErrorOf(const std::string& json) {
  try {
    ParseScene(json, kScenes, nullptr, "test.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(WorldTest, InlineSceneParses) {
  const Scene s = ParseScene(kBase, kScenes, nullptr, "test.json");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.table.label, 4);
  // The table is turned by 90 deg, so the table-frame x of "on_table" points along world y.
  const Eigen::Vector3d p = s.objects[0].X_WO.translation();
  EXPECT_NEAR(p.x(), 1 - 0.2, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  EXPECT_NEAR(p.z(), 0.7, 1e-12);
  EXPECT_NEAR(s.objects[1].mesh->Bounds().sizes().z(), 0.21f, 1e-6f);  // juice box, z scaled 2x
  EXPECT_DOUBLE_EQ(s.objects[1].mass_kg, 0.3);
  EXPECT_EQ(s.objects[2].material, Material::kTranslucent);
  EXPECT_DOUBLE_EQ(s.robot.joint_positions.at("elbow_flex_joint"), -1.0);
  EXPECT_NEAR(s.robot.X_WB.translation().x(), 0.1, 1e-12);
}

TEST(WorldTest, ErrorsNameTheFileFieldAndProblem) {
  auto has = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nexpected: " << part;
  };
  const std::string xyz = ErrorOf(Replace(kBase, "[1, 0.2, 0.7]", "[1, 0.2]"));
  has(xyz, "test.json: objects[1].pose.xyz: expected an array of 3 numbers");
  has(ErrorOf(Replace(kBase, R"("mass_kg": 0.3)", R"("mas_kg": 0.3)")),
      "objects[1]: unknown key 'mas_kg'");
  has(ErrorOf(Replace(kBase, "builtin:soup_can", "builtin:soup_pot")),
      "objects[0].mesh: unknown built-in object 'soup_pot'");
  has(ErrorOf(Replace(kBase, "builtin:soup_can", "meshes/nothing.obj")),
      "objects[0].mesh: cannot resolve");
  has(ErrorOf(Replace(kBase, "[0.1, 0.2], \"yaw", "[0.1, 0.9], \"yaw")), "objects[0].on_table.xy");
  has(ErrorOf(Replace(kBase, R"("height_m": 0.7)", R"("height_m": "high")")),
      "table.height_m: expected a number");
  has(ErrorOf(Replace(kBase, "elbow_flex_joint", "elbow_joint")),
      "robot.joints.elbow_joint: robot 'tandem_arm' has no such joint");
  has(ErrorOf(Replace(kBase, R"("camera_optical_frame")", R"("camera")")), "robot.camera_frame");
  has(ErrorOf(Replace(kBase, R"("name": "c", )", R"("name": "a", )")),
      "objects[2].name: 'a' is used twice");
  has(ErrorOf(Replace(kBase, R"("rgba": [0.1, 0.2, 0.3, 1])", R"("rgba": [0.1, 0.2, 3, 1])")),
      "objects[1].rgba");
  has(ErrorOf(Replace(kBase, "\"name\": \"t\",", "\"name\": \"t\",,")),
      "test.json: not valid JSON");
  has(ErrorOf(Replace(kBase, R"("on_table": {"xy": [-0.2, -0.3]})",
                      R"("on_table": {"xy": [-0.2, -0.3]}, "pose": {})")),
      "objects[2]: give exactly one of 'pose' and 'on_table'");
  has(ErrorOf(Replace(kBase, R"("name": "c", )", R"("name": "c", "material": "textured", )")),
      "objects[2].material: 'textured' but mesh");
}

TEST(WorldTest, SceneToJsonRoundTrips) {
  const Scene a = LoadSceneFile(DefaultScenePath());
  const std::string json = SceneToJson(a);
  const Scene b = ParseScene(json, a.source.parent_path(), nullptr, "round trip");
  EXPECT_EQ(SceneToJson(b), json);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
    EXPECT_TRUE(a.objects[i].X_WO.isApprox(b.objects[i].X_WO, 1e-9));
    EXPECT_EQ(a.objects[i].material, b.objects[i].material);
    EXPECT_TRUE(a.objects[i].rgba.isApprox(b.objects[i].rgba));
  }
  EXPECT_TRUE(a.table.X_WT.isApprox(b.table.X_WT, 1e-9));
  EXPECT_EQ(a.robot.urdf, b.robot.urdf);
  EXPECT_EQ(a.robot.joint_positions, b.robot.joint_positions);
  // The inline scene (scaled object, rotated table and robot) too.
  const Scene c = ParseScene(kBase, kScenes, nullptr, "c");
  const Scene d = ParseScene(SceneToJson(c), kScenes, nullptr, "d");
  EXPECT_TRUE(c.objects[1].scale.isApprox(d.objects[1].scale));
  EXPECT_TRUE(c.robot.X_WB.isApprox(d.robot.X_WB, 1e-9));
  EXPECT_TRUE(c.table.X_WT.isApprox(d.table.X_WT, 1e-9));
}

TEST(WorldTest, ResourceRootHoldsRobotsAndScenes) {
  const fs::path root = ResourceRoot();
  EXPECT_TRUE(fs::is_directory(root / "robots"));
  EXPECT_TRUE(fs::is_regular_file(DefaultScenePath()));
  ::setenv("TANDEM_HOME", "/nonexistent", 1);
  EXPECT_THROW(ResourceRoot(), std::runtime_error);
  ::setenv("TANDEM_HOME", root.c_str(), 1);
  EXPECT_EQ(ResourceRoot(), root);
  ::unsetenv("TANDEM_HOME");
}

}  // namespace
}  // namespace tandem::scene

namespace tandem::scene {
namespace {

// Issue 14: the Doro scene maps package://example-robot-data to the shared data's folder with
// "packages"; the robot loads with the real Jaco's meshes; a missing folder names the field.
TEST(WorldTest, PackagesMapANamedPackageToItsFolder) {
  const Scene s = LoadSceneFile(fs::path(TANDEM_SOURCE_DIR) / "scenes/doro_rows.json");
  ASSERT_EQ(s.robot.packages.count("example-robot-data"), 1u);
  EXPECT_TRUE(fs::is_directory(s.robot.packages.at("example-robot-data") / "robots"));
  const RobotModel robot = LoadPlacedRobot(s.robot);
  const std::vector<double> q = InitialJointPositions(robot, s.robot);
  // Tilted 0.75 rad, the camera looks down at the table from about 1.35 m (1.43 m level).
  const Eigen::Isometry3d X_WC = LinkPose(robot, q, s.robot.camera_frame, s.robot.X_WB);
  EXPECT_NEAR(X_WC.translation().z(), 1.35, 0.03);
  EXPECT_LT(X_WC.linear().col(2).z(), -0.5);
  // Written back, the map is there.
  EXPECT_NE(SceneToJson(s).find("example-robot-data"), std::string::npos);
  const std::string missing = Replace(
      kBase, R"("package_paths": ["../robots"],)",
      R"("package_paths": ["../robots"], "packages": {"example-robot-data": "/nonexistent/dir"},)");
  const std::string e = ErrorOf(missing);
  EXPECT_NE(e.find("robot.packages.example-robot-data"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

}  // namespace
}  // namespace tandem::scene

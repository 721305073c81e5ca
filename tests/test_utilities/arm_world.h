#pragma once
// The fixed-base arm at its table (scenes/arm_table.json, the table lowered to 0.60 m), and
// scenes of one object alone on it: shared by the compliant action and recovery motion tests.
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/robot_model.h"
#include "scene/scene_robot.h"
#include "scene/world.h"

namespace tandem::testing {

namespace fs = std::filesystem;

struct ArmWorld {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q_home;
};

/**
 * The arm_table scene with its table (and the objects on it) lowered to kTableTop_m: at the
 * file's 0.75 m, 9 cm under the shoulder, the arm reaches no palm-down pose above the table
 * without its palm meeting its forearm (wrist flex limit 2 rad), and its home pose
 * intersects the table.
 */
constexpr double kTableTop_m = 0.60;

inline ArmWorld LoadArm() {
  ArmWorld w;
  w.scene = scene::LoadSceneFile(fs::path(TANDEM_SOURCE_DIR) / "scenes" / "arm_table.json");
  const double drop = w.scene.table.X_WT.translation().z() - kTableTop_m;
  w.scene.table.height_m -= drop;
  w.scene.table.X_WT.translation().z() -= drop;
  for (auto& o : w.scene.objects) o.X_WO.translation().z() -= drop;
  w.robot = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(w.scene.robot));
  w.q_home = scene::InitialJointPositions(*w.robot, w.scene.robot);
  return w;
}

inline double TableTop(const scene::Scene& s) { return s.table.X_WT.translation().z(); }

/** The scene with `object` alone on the table at (x, y) and yaw. */
inline scene::Scene Alone(const scene::Scene& base, scene::SceneObject object, double x, double y,
                          double yaw_rad) {
  scene::Scene s = base;
  object.X_WO = Eigen::Translation3d(x, y, TableTop(base)) *
                Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  object.label = 1;
  s.objects = {object};
  return s;
}

inline scene::SceneObject Box(const Eigen::Vector3f& size_m, double mass_kg) {
  scene::TriMesh mesh = scene::MakeBox(size_m);
  for (auto& p : mesh.positions) p.z() += 0.5f * size_m.z();  // frame at the base center
  scene::SceneObject o;
  o.name = "box";
  o.mesh_uri = "box";
  o.mesh = std::make_shared<const scene::TriMesh>(std::move(mesh));
  o.mass_kg = mass_kg;
  return o;
}

}  // namespace tandem::testing

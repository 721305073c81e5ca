#pragma once
// The default scene with its robot loaded as the app loads it, for sim and planning tests.

#include <memory>
#include <string>
#include <vector>

#include "scene/kinematics.h"
#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::testing {

struct DefaultWorld {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q_home;  // the scene's initial joints

  static DefaultWorld Load() {
    DefaultWorld w;
    w.scene = scene::LoadSceneFile(scene::DefaultScenePath());
    scene::RobotLoadOptions options;
    for (const auto& dir : w.scene.robot.package_paths) options.resolver.AddSearchPath(dir);
    w.robot = std::make_unique<scene::RobotModel>(
        scene::RobotModel::LoadUrdfFile(w.scene.robot.urdf, options));
    w.q_home = w.robot->DefaultPositions();
    for (const auto& [joint, value] : w.scene.robot.joint_positions) {
      scene::SetJointPosition(*w.robot, joint, value, w.q_home);
    }
    return w;
  }
};

/** The 7 arm joints of tandem_mm, base first. */
inline std::vector<std::string> ArmJoints() {
  return {"shoulder_pan_joint", "shoulder_lift_joint", "shoulder_roll_joint", "elbow_flex_joint",
          "forearm_roll_joint", "wrist_flex_joint",    "wrist_roll_joint"};
}

}  // namespace tandem::testing

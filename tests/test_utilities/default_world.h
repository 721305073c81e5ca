#pragma once
// The default scene with its robot loaded as the app loads it, for sim and planning tests.

#include <memory>
#include <string>
#include <vector>

#include "scene/kinematics.h"
#include "scene/robot_model.h"
#include "scene/scene_robot.h"
#include "scene/world.h"

namespace tandem::testing {

struct DefaultWorld {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q_home;  // the scene's initial joints

  static DefaultWorld Load() {
    DefaultWorld w;
    w.scene = scene::LoadSceneFile(scene::DefaultScenePath());
    w.robot = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(w.scene.robot));
    w.q_home = scene::InitialJointPositions(*w.robot, w.scene.robot);
    return w;
  }
};

/** The 7 arm joints of tandem_mm, base first. */
inline std::vector<std::string> ArmJoints() {
  return {"shoulder_pan_joint", "shoulder_lift_joint", "shoulder_roll_joint", "elbow_flex_joint",
          "forearm_roll_joint", "wrist_flex_joint",    "wrist_roll_joint"};
}

}  // namespace tandem::testing

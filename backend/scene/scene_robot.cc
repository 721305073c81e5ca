#include "scene/scene_robot.h"

#include "scene/kinematics.h"

namespace tandem::scene {

RobotModel LoadPlacedRobot(const RobotPlacement& placement, MeshCache* cache) {
  RobotLoadOptions options;
  for (const auto& dir : placement.package_paths) options.resolver.AddSearchPath(dir);
  for (const auto& [name, dir] : placement.packages) options.resolver.MapPackage(name, dir);
  return RobotModel::LoadUrdfFile(placement.urdf, options, cache);
}

std::vector<double> InitialJointPositions(const RobotModel& robot,
                                          const RobotPlacement& placement) {
  std::vector<double> q = robot.DefaultPositions();
  for (const auto& [joint, value] : placement.joint_positions) {
    SetJointPosition(robot, joint, value, q);
  }
  return q;
}

}  // namespace tandem::scene

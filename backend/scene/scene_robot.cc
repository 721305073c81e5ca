#include "scene/scene_robot.h"

#include <cmath>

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
    // A continuous joint's angle is kept in [-pi, pi], as the planners' joint spaces bound it
    // (a scene may say 4.8 rad, as Kinova's home pose does).
    const auto j = robot.FindJoint(joint);
    const bool wrap = j && robot.joints()[static_cast<size_t>(*j)].type == JointType::kContinuous;
    SetJointPosition(robot, joint, wrap ? std::remainder(value, 2 * M_PI) : value, q);
  }
  return q;
}

}  // namespace tandem::scene

#pragma once
/** @file The robot a scene places: its model loaded as the scene says, and its initial joints. */

#include <vector>

#include "scene/mesh.h"
#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::scene {

/**
 * Loads `placement.urdf` with `placement.package_paths` on the mesh search path and
 * `placement.packages` mapped. Throws as
 * RobotModel::LoadUrdfFile (the message names the file and element).
 */
RobotModel LoadPlacedRobot(const RobotPlacement& placement, MeshCache* cache = nullptr);

/** The model's default positions with `placement.joint_positions` applied (model order);
 * continuous joints' angles wrapped to [-pi, pi]. */
std::vector<double> InitialJointPositions(const RobotModel& robot, const RobotPlacement& placement);

}  // namespace tandem::scene

#pragma once
/**
 * @file What the simulated sensors see (issue 12): the simulator implements the robot
 * interface's camera by rendering its physics state, so the renderer that plays the camera
 * (and the page's view of the simulated robot's surroundings) needs the objects where physics
 * holds them. This is that feed and nothing else: the sensor simulation's input, never a
 * decision's. tests/common/truth_door_test.cc lists its includers (the robot executor, which
 * publishes the physics state to the renderer) and fails on any other outside sim.
 */

#include <Eigen/Geometry>
#include <vector>

#include "sim/sim_world.h"

namespace tandem::sim {

/** The object poses (Scene::objects order) the simulated camera renders now. */
std::vector<Eigen::Isometry3d> SensorScenePoses(const SimWorld& world);

}  // namespace tandem::sim

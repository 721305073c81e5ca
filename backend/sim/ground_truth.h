#pragma once
/**
 * @file The one door to the simulator's truth (issue 12): what only the simulator knows and a
 * real robot never would, such as where each object really is. Read it only to judge outcomes
 * (lifted, placed, collisions), to score the experiments, to play the simulated operator (a
 * human who can see), or for the page's "simulation truth" overlay, labelled as such.
 * Everything that decides (perception, planning, task execution, the page's choices) uses
 * the robot's own sensors. tests/common/truth_door_test.cc lists the includers and fails,
 * naming the file, when anything else includes this header.
 */

#include <Eigen/Geometry>
#include <vector>

#include "sim/sim_world.h"

namespace tandem::sim {

/** Where each scene object really is now (Scene::objects order, the mesh frame O). */
std::vector<Eigen::Isometry3d> TrueObjectPoses(const SimWorld& world);

}  // namespace tandem::sim

#pragma once
/**
 * @file The oracle (issue 12): a planning world built from the simulator's truth, for what
 * must plan without perception and says so: `tandem pick --object NAME` on a scene file, the
 * experiment's `--plan-on-truth` comparison and tests of the planner and executor. It is the
 * only way a PickRunner plans on the truth, and the world it builds is marked
 * PlanningWorld::oracle; the robot's own picks plan on its world model (task/planning_world.h).
 */

#include <optional>
#include <string>
#include <vector>

#include "grasp/grasp_types.h"
#include "task/pick_runner.h"
#include "task/planning_world.h"

namespace tandem::experiment {

/**
 * The runner's simulated scene as it stands now, as a planning world: the table with its
 * legs, every object's true mesh at its true pose, ids = scene indices, models = object
 * names, no voxels. Grasps are left to the runner (generated from the mesh on first use).
 */
task::PlanningWorld OraclePlanningWorld(const task::PickRunner& runner);

/** Scene index of the object named `name` in the runner's scene, or -1. */
int OracleObjectIndex(const task::PickRunner& runner, const std::string& name);

/**
 * Sets the oracle world on the runner (and the oracle as its re-look before a retry,
 * PickRunner::SetReperceive) and returns a pick of `name` in it (perceived_object = its scene
 * index); nullopt when the scene has no such object. *names gets the scene's object
 * names then, comma separated, when given.
 */
std::optional<task::PickRequest> OraclePick(task::PickRunner& runner, const std::string& name,
                                            std::string* names = nullptr);

/** The grasps of scene object `index`'s true mesh, best first (what a pick of it counts). */
std::vector<grasp::GraspCandidate> OracleGrasps(const task::PickRunner& runner, int index);

}  // namespace tandem::experiment

#pragma once
/**
 * @file What the robot plans against (issue 12, item 3): its perceived world model as
 * collision bodies, and nothing the simulator knows. The support surface becomes a table top
 * (no legs: the robot saw only the top), each fitted object its model's mesh at the fitted
 * pose, and the occupied voxels (what no support and no fit explains) stay voxels. A
 * PickRunner given a PlanningWorld (PickRunner::SetPlanningWorld) checks every motion of a
 * pick or a drive against it, takes grasps from the fitted model, and judges nothing with it:
 * the outcome stays physics' (sim/outcome_judge.h).
 */

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "grasp/object_database.h"
#include "perception/world_model.h"
#include "scene/world.h"

namespace tandem::task {

/** The perceived world as collision bodies. */
struct PlanningWorld {
  /**
   * The support as `table` (top only; thickness_m of solid below its plane), the fitted
   * objects as `objects` (name "perceived_<id>", the model's mesh, the fitted pose), and the
   * robot's placement. Without a perceived support the table is absent (size zero).
   */
  scene::Scene scene;
  /** The world model's id and the model name of each object (scene.objects order). */
  std::vector<int> object_ids;
  std::vector<std::string> models;
  /** Each object's grasps in its frame O, best first (the model's, ObjectModel::grasps). */
  std::vector<std::vector<grasp::GraspCandidate>> grasps_O;
  /** Occupied voxel centres (world) and their side, m. */
  std::vector<Eigen::Vector3d> voxels_W;
  double voxel_m = 0.015;
  bool has_support = false;
  /** The support stands on legs the robot can hit (an oracle's table; a perceived top has none). */
  bool support_legs = false;
  /**
   * Built from the simulator's truth (experiment/oracle_world.h), not perceived: what an
   * experiment's "--plan-on-truth" or a test plans on, reported as an oracle.
   */
  bool oracle = false;

  /** Index in scene.objects of world-model object `id`, or -1. */
  int FindId(int id) const;
};

/** A fit of `model` at X_WO as a world-model object (the box of the model's mesh in O). */
perception::PerceivedObject PerceivedFit(const grasp::ObjectModel& model,
                                         const Eigen::Isometry3d& X_WO, double fitness,
                                         const std::string& snapshot_id);

/** Tuning of PlanningWorldFrom. */
struct PlanningWorldParams {
  /** Solid assumed under a support's plane, m (> 0). */
  double support_thickness_m = 0.05;
  /** Voxels lower than this above the floor (z = 0, where the robot stands) are the floor, m. */
  double floor_clearance_m = 0.03;
  /**
   * What a seen surface hides: each occupied voxel also fills the unknown voxels behind it,
   * away from the last camera, this deep (a post's hidden back), m (>= 0).
   */
  double shadow_depth_m = 0.05;
  /**
   * Voxels within this of a fitted object's box are the object's (a grasp may touch them;
   * AddObject forgot most, later frames' fringe stays), m (>= 0).
   */
  double object_margin_m = 0.02;
};

/**
 * The planning world of `model`: the support under the highest hull (the table the objects
 * stand on) as a rectangle along the hull's principal axes; objects whose model `models`
 * lacks are left out (their voxels are still occupancy until AddObject forgot them).
 */
PlanningWorld PlanningWorldFrom(const perception::WorldModel& model,
                                const grasp::ObjectDatabase& models,
                                const scene::RobotPlacement& robot,
                                const PlanningWorldParams& params = {});

}  // namespace tandem::task

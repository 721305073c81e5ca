#pragma once
/** @file Collision queries of a robot against a scene and itself (Bullet, collision only). */

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::sim {

/** Parameters of a CollisionChecker. */
struct CollisionCheckerParams {
  /**
   * Pairs closer than this at any of the home configurations are never checked (like an
   * SRDF's disabled pairs, computed automatically): robot-robot pairs within twice this
   * distance and robot-scene pairs (the floor under the wheels) within it, m (>= 0).
   */
  double home_contact_distance_m = 0.0025;
  /** Distance two robot links must keep from each other, m (>= 0). */
  double self_padding_m = 0.0;
  /** Include the floor (z = 0 plane as a thin slab) as an obstacle. */
  bool include_floor = true;
  /** Include the table (top and legs); off for a robot alone (`tandem plan` without a scene). */
  bool include_table = true;
  /** Square legs of the table, side in m, inset by one side (as render::DrawListOptions). */
  double table_leg_width_m = 0.05;
  /**
   * The table's legs: off for a perceived support (task::PlanningWorld), of which the robot
   * saw only the top; what it saw below is occupancy.
   */
  bool table_legs = true;
};

/** One colliding pair: names of the two bodies (robot link, object, "table" or "floor"). */
struct CollisionPair {
  std::string a, b;
  /** Signed distance after padding, m (negative: penetration of the padded shapes). */
  double distance_m = 0;
};

/** What a collision query found. */
struct CollisionReport {
  std::vector<CollisionPair> pairs;
};

/**
 * A collision-only Bullet world with the robot's links (reduced convex hulls of their
 * collision geometry, or of the visuals for a link without any) and the scene's table,
 * floor and objects (one reduced hull per object). For planning's validity check.
 *
 * Adjacent links (joined by one joint, skipping links without geometry) and pairs already
 * in contact at the home configurations are disabled. Not thread-safe: one checker per
 * planning thread (each has its own Bullet world). Holds no reference to the scene; the
 * robot model must outlive it.
 */
class CollisionChecker {
 public:
  /**
   * `home_configurations`: full position vectors at which the robot is known to be valid
   * (e.g. the scene's initial joints); none means the model's DefaultPositions().
   * Throws std::invalid_argument for a configuration of the wrong size or a bad parameter.
   */
  CollisionChecker(const scene::Scene& scene, const scene::RobotModel& robot,
                   const std::vector<std::vector<double>>& home_configurations = {},
                   const CollisionCheckerParams& params = {});
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /**
   * Whether the robot at full positions q (model order; root at the scene's X_WB) comes
   * closer than `padding_m` (>= 0) to a scene body, or closer than self_padding_m to one of
   * its own links. Fills `report` (when given) with every such pair. About 10 us a call for
   * tandem_mm in the default scene (see the planning benchmark).
   */
  bool InCollision(const std::vector<double>& q, double padding_m,
                   CollisionReport* report = nullptr);

  /**
   * Replaces the occupied space (a perceived world's voxels, task::PlanningWorld): cubes of
   * side voxel_m (> 0) centred at centers_W. InCollision then also checks the robot against
   * them in two stages: the links' boxes (and carried objects' boxes) as covering spheres
   * against a distance field of the voxels (exact EDT over their bounds grown by 25 cm), and
   * only a link whose spheres come near a voxel is tested exactly, its padded hull against the
   * voxels as Bullet boxes (runs along x). A link that touches them at a home configuration is
   * not checked (as DisableAtHome does for the floor). Reported as "occupancy". About as fast
   * as the checker without voxels (world_model_bench); a Bullet body per voxel in the main
   * world cost 15 times that.
   */
  void SetOccupancy(const std::vector<Eigen::Vector3d>& centers_W, double voxel_m);
  /** Voxels the occupancy holds now. */
  int occupancy_voxels() const;

  /** Moves scene object `index` (Scene::objects order) to X_WO, e.g. from the physics world. */
  void SetObjectPose(int index, const Eigen::Isometry3d& X_WO);
  /** Leaves object `index` out of queries while disabled (the object being grasped). */
  void SetObjectEnabled(int index, bool enabled);
  /**
   * Carries object `index` with robot link `link` at X_LO (its pose in the link frame): it
   * then counts as part of that link (checked against the scene and non-adjacent links).
   * Detach with DetachObject, which leaves it where it was last placed.
   */
  void AttachObject(int index, const std::string& link, const Eigen::Isometry3d& X_LO);
  void DetachObject(int index);
  /**
   * Allows (or forbids again) contact between object `index` and robot link `link`: while
   * allowed the pair is not checked (a target object between the fingers during a grasp).
   * Throws std::invalid_argument for an unknown link.
   */
  void SetContactAllowed(int index, const std::string& link, bool allowed);

  /** The disabled pairs (by name), for diagnostics and the README. */
  std::vector<std::pair<std::string, std::string>> DisabledPairs() const;
  /** Number of InCollision calls so far. */
  long num_checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::sim

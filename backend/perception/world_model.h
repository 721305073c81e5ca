#pragma once
/**
 * @file The robot's perceived world (issue 12): what it knows from its own sensors and
 * nothing else. Updated from every snapshot: the support surfaces (a RANSAC plane with the
 * hull of its inliers, or the operator's three points), the objects it fitted (model, pose,
 * fitness, the snapshot), and everything else as occupancy (an OctoMap of the points that no
 * support and no fitted object explains, free space cleared along the camera rays). The
 * robot's own body is filtered out of every cloud first (a self-filter, as MoveIt's).
 *
 * Plain values in, plain values out; OctoMap stays inside (internal_occupancy.cc).
 */

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/oriented_box.h"
#include "common/snapshot.h"
#include "perception/facets.h"

namespace tandem::perception {

/** A support surface the robot perceived. */
struct PerceivedSupport {
  SupportSurface plane;  ///< source "ransac" (fitted to a frame) or "operator" (3 points)
  /** Convex hull of the inliers projected onto the plane, world, counter-clockwise about n. */
  std::vector<Eigen::Vector3d> hull_W;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  /** The hull's extents along its two principal axes in the plane (length >= width), m. */
  Eigen::Vector2d extent_m = Eigen::Vector2d::Zero();
  /** Height of the centroid above the world's z = 0 (the table height for a level table). */
  double height_m = 0;
  int inliers = 0;
  std::string snapshot_id;
  /** Whether p_W projects into the hull grown by margin_m (anywhere for an operator plane). */
  bool OverHull(const Eigen::Vector3d& p_W, double margin_m = 0) const;
};

/** An object the robot fitted to a selection. */
struct PerceivedObject {
  int id = 0;         ///< given by AddObject, unique within the model
  std::string model;  ///< the model's name (the object database's)
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double fitness = 0;
  std::string snapshot_id;
  /** The model's bounding box in its own frame O (min, max corners), m. */
  Eigen::Vector3d box_min_O = Eigen::Vector3d::Zero(), box_max_O = Eigen::Vector3d::Zero();
  /** Whether p_W lies within margin_m of the box. */
  bool Explains(const Eigen::Vector3d& p_W, double margin_m) const;
};

/** Tuning of a WorldModel. */
struct WorldModelParams {
  /**
   * Occupancy resolution (0.005..0.05). 1.5 cm keeps an update of a 640x480 frame near 45 ms
   * on 2 CPU cores; 1 cm triples it (world_model_bench prints both).
   */
  double voxel_m = 0.015;
  double max_range_m = 3.0;  ///< farther points are ignored
  int pixel_stride = 4;      ///< every n-th pixel in both directions (1..8)
  double plane_distance_m = 0.01;
  int plane_min_inliers = 1500;  ///< fewer: no support from this frame
  /**
   * Free space is recorded up to this height above the frame's support (the arm's workspace
   * over the table); the air above stays unknown. 0: all along the rays.
   */
  double free_height_m = 0.6;
  /** The distance field: distances are clamped here, m (0.05..1). */
  double max_distance_m = 0.3;
  /** The field's extent over the support: its hull grown by this, and up to field_height_m. */
  double field_margin_m = 0.3;
  double field_height_m = 1.0;
  /** Points closer than this to a support (and over its hull) or to an object are explained. */
  double explained_margin_m = 0.015;
  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

/** What one Update did. */
struct WorldModelUpdate {
  int points = 0;         ///< valid points taken (after the stride and max range)
  int self_filtered = 0;  ///< of those, inside the robot's body
  int on_supports = 0;    ///< explained by a support
  int on_objects = 0;     ///< explained by a fitted object
  int occupied = 0;       ///< the rest: marked occupied
  bool support_found = false;
  /** Fitted objects the frame sees through (gone from where they were fitted), forgotten. */
  int objects_forgotten = 0;
  double self_filter_ms = 0, planes_ms = 0, occupancy_ms = 0, field_ms = 0, total_ms = 0;
};

/** What the model says of a point. */
enum class Occupancy { kUnknown, kFree, kOccupied };

class WorldModel {
 public:
  explicit WorldModel(const WorldModelParams& params = {});
  ~WorldModel();
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  /**
   * Integrates a snapshot: drops the points inside `body` (the robot's padded link boxes at
   * its measured joints, scene::RobotBodyBoxes),
   * forgets fitted objects it sees through (moved away), fits the dominant plane (replacing a
   * RANSAC support it matches, else adding one; an operator support stays), and inserts the rest
   * into the occupancy: every point clears the voxels along its ray from the camera, the
   * unexplained ones are marked occupied. A snapshot without depth changes nothing.
   */
  WorldModelUpdate Update(const Snapshot& snapshot, const std::vector<OrientedBox>& body = {});

  /** Sets the operator's support (paper 001's three points); it replaces a RANSAC one. */
  void SetOperatorSupport(const SupportSurface& plane, const std::string& snapshot_id = "");
  const std::vector<PerceivedSupport>& supports() const { return supports_; }
  /** The support under p_W: the highest one p_W is above and over the hull of; or none. */
  std::optional<PerceivedSupport> SupportUnder(const Eigen::Vector3d& p_W) const;

  /** Adds a fitted object and forgets the occupied voxels it explains. Returns its id. */
  int AddObject(PerceivedObject object);
  /** Moves a fit (the robot put the object there); false for an unknown id. */
  bool MoveObject(int id, const Eigen::Isometry3d& X_WO);
  /** Removes a wrong fit (the operator's call); false for an unknown id. */
  bool RemoveObject(int id);
  const std::vector<PerceivedObject>& objects() const { return objects_; }

  Occupancy At(const Eigen::Vector3d& p_W) const;
  /** Whether any occupied voxel lies within radius_m of c_W (voxel centers, grown by half). */
  bool SphereHitsOccupied(const Eigen::Vector3d& c_W, double radius_m) const;
  /**
   * The fraction (0..1) of the box between min_W and max_W that no frame has seen (neither
   * free nor occupied), sampled at the voxels' centres: the head looks there before the arm
   * moves in (task::LookHooks). 1 for an empty box.
   */
  double UnknownFraction(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) const;
  /** Forgets the occupied voxels inside the axis-aligned box (a grasped object's, attached). */
  void ClearBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W);
  /**
   * Distance from p_W to the nearest occupied voxel's center, m, from a distance field kept
   * over the support (its hull grown by field_margin_m, from just under it to field_height_m
   * above; DynamicEDT3D). max_distance_m when farther, or outside the field, or before any
   * support was seen.
   */
  double ObstacleDistance(const Eigen::Vector3d& p_W) const;
  /**
   * Whether a sphere comes closer than its radius plus padding_m to what the robot perceived:
   * an occupied voxel, a support (solid below its plane, within its hull) or a fitted object's
   * box.
   */
  bool SpheresHitObstacles(const std::vector<Sphere>& spheres, double padding_m = 0) const;
  /** Centers of the occupied voxels, world. */
  std::vector<Eigen::Vector3d> OccupiedVoxels() const;
  size_t OccupiedVoxelCount() const;
  /** Voxels known (free or occupied). */
  size_t KnownVoxels() const;
  const WorldModelParams& params() const { return params_; }
  /** Where the camera was at the last Update with depth; none before one. */
  const std::optional<Eigen::Vector3d>& last_camera_W() const { return last_camera_W_; }

 private:
  struct Occupancy3d;
  /** The valid points (strided, within range) outside the body: world, and camera frame in
   * points_C (zero = none) for the plane fit. */
  std::vector<Eigen::Vector3d> TakePoints(const Snapshot& snap,
                                          const std::vector<OrientedBox>& body,
                                          Image<float>& points_C, WorldModelUpdate& up) const;
  /**
   * Forgets the fitted objects that the frame sees through: at the box's centre and around
   * it the depth reads beyond the whole box (the object was moved away). Returns how many.
   */
  int ForgetSeenThrough(const Snapshot& snap);
  /** Fits the frame's dominant plane and replaces (or adds) the support it is. */
  void UpdateSupports(const Image<float>& points_C, const std::vector<Eigen::Vector3d>& world,
                      const Snapshot& snap, WorldModelUpdate& up);
  /** Whether a support or a fitted object explains p (counting which in up). */
  bool Explained(const Eigen::Vector3d& p, WorldModelUpdate& up) const;
  /** Clears along every ray from origin_W (up to free_height_m over `support` when given);
   * marks the unexplained ends occupied. */
  void InsertOccupancy(const std::vector<Eigen::Vector3d>& world, const Eigen::Vector3d& origin_W,
                       const PerceivedSupport* support, WorldModelUpdate& up);
  /** Brings the distance field up to date with the occupancy (rebuilt over a new support). */
  void RefreshField();
  WorldModelParams params_;
  std::vector<PerceivedSupport> supports_;
  std::vector<PerceivedObject> objects_;
  int next_object_id_ = 1;
  std::optional<Eigen::Vector3d> last_camera_W_;
  std::unique_ptr<Occupancy3d> occupancy_;
};

}  // namespace tandem::perception

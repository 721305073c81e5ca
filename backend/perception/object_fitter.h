#pragma once
/**
 * @file From a selection mask to an object (paper 000, sec. IV: "automatically finds
 * corresponding 3D points and matches those points to an object model"): the mask's points,
 * cleaned of outliers and of the support plane, matched against every candidate PointModel
 * by an upright initial alignment and ICP; the best model, its pose and score. The models
 * are the caller's (grasp::ObjectDatabase::point_models() for the scene's objects).
 */

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "common/camera.h"
#include "common/cancel.h"
#include "common/image.h"
#include "common/snapshot.h"
#include "perception/point_model.h"

namespace tandem::perception {

/** Parameters of FitObject. Lengths in meters. Defaults suit table-top objects at 0.5-2 m. */
struct ObjectFitParams {
  // --- Points.
  /** Fewer points under the mask, or left after cleaning, than this = no_fit. >= 3. */
  int min_points = 60;
  /** Voxel size the cleaned points are thinned to before matching. [0, 0.02]; 0 = off. */
  double voxel_m = 0.003;
  /** Largest gap inside one object (Euclidean clustering keeps the largest cluster). > 0. */
  double cluster_tolerance_m = 0.012;
  /** Statistical outlier removal: neighbours per point, and the cut in std devs. */
  int outlier_neighbors = 12;
  double outlier_stddev = 2.5;

  // --- Support plane (found by RANSAC in a band of pixels around the mask).
  /** Width of the band around the mask's bounding box, pixels. >= 2. */
  int support_band_px = 40;
  /** Plane inlier distance, and the height above it below which points are dropped. */
  double support_distance_m = 0.006;
  /** Largest angle of the support's normal from world +z, degrees. (0, 60]. */
  double support_max_tilt_deg = 20;

  // --- Matching.
  /** Yaws tried per model without rotational symmetry (evenly spaced). >= 1. */
  int yaw_steps = 12;
  /** How many initial yaws per model are refined by ICP (best initial scores). >= 1. */
  int icp_candidates = 12;
  /** ICP: correspondences farther than this are ignored (coarse stage; fine = 1/3 of it). */
  double icp_max_correspondence_m = 0.02;
  /** ICP iterations per stage. >= 1. */
  int icp_iterations = 20;
  /** A scene point within this of the model surface is an inlier (and vice versa). > 0. */
  double inlier_distance_m = 0.006;
  /** Best fitness below this = status no_fit. [0, 1]. */
  double min_fitness = 0.75;

  // --- Outline only (glass: perception/silhouette_fit.h).
  /**
   * Fewer of the mask's pixels than this fraction with a depth reading: the object is fitted
   * by its silhouette standing on the support instead of its points. [0, 1]; 0 = never.
   */
  double silhouette_depth_fraction = 0.35;
  /** The silhouette fit's IoU below this = no_fit. (0, 1]. */
  double silhouette_min_iou = 0.70;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

enum class ObjectFitStatus {
  kOk,         ///< a model fits; model, X_WO and fitness are set
  kNoFit,      ///< too few points, or no model scores min_fitness (message says which)
  kCancelled,  ///< the token fired; the rest is unspecified
};

/** "ok", "no_fit", "cancelled". */
const char* ObjectFitStatusName(ObjectFitStatus status);

/** How well one model fits, at its best pose. */
struct ModelFitScore {
  std::string model;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /**
   * Harmonic mean of inlier_fraction and coverage, in [0, 1]: high only when the points lie
   * on the model and the model's visible side is where the points are.
   */
  double fitness = 0;
  double inlier_fraction = 0;  ///< points within inlier_distance_m of the model surface
  /**
   * Of the model's points the camera would see at X_WO (z-buffered; where the depth image
   * says something else is in front, the point does not count), the fraction with a
   * scene point within inlier_distance_m.
   */
  double coverage = 0;
  double rms_m = 0;  ///< RMS distance of the inlier points to the model
};

/** The outcome of FitObject. */
struct ObjectFit {
  ObjectFitStatus status = ObjectFitStatus::kNoFit;
  std::string message;  ///< why, when not ok
  /** Index into the fit's models of the best model; -1 when none was scored. */
  int model_index = -1;
  ModelFitScore best;                 ///< the best model's score (status ok or a weak no_fit)
  std::vector<ModelFitScore> scores;  ///< every model scored, best first
  int mask_points = 0;                ///< mask pixels with a valid 3D point
  int mask_pixels = 0;                ///< pixels of the mask
  /** "points" (ICP on the mask's points) or "silhouette" (the outline on the support). */
  std::string method = "points";
  int used_points = 0;         ///< points matched after cleaning and thinning
  bool support_found = false;  ///< a support plane was found around the mask
  Eigen::Vector3d support_normal_W = Eigen::Vector3d::UnitZ();
  double support_offset_m = 0;  ///< the plane: support_normal_W . p_W = support_offset_m
  struct Timing {
    double points_ms = 0, support_ms = 0, clean_ms = 0, match_ms = 0, total_ms = 0;
  } timing;
};

/** What the camera saw, for visibility reasoning (FitObjectToPoints). */
struct FitView {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /** Measured depth in C (0 = none), intrinsics' size; nullptr = no occlusion reasoning. */
  const DepthImage* depth_m = nullptr;
};

/** A support plane n . p_W = offset_m, n pointing up (away from the support). */
struct SupportPlane {
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  double offset_m = 0;
};

/**
 * Fits `models` to the object under `mask` (255 = object; the snapshot's size) in
 * `snapshot`: the mask's valid points of cloud_C, moved to W by X_WC; the support plane
 * around the mask (RANSAC on the band of pixels outside it, normal near +z_W) and points
 * within support_distance_m above it (or below) dropped; the largest Euclidean cluster kept;
 * statistical outliers removed; voxel thinning; then FitObjectToPoints. Without a plane the
 * support is horizontal at the lowest cleaned point. Polls `cancel` between stages and
 * models. Throws std::invalid_argument if the mask's size differs from the snapshot's, or
 * naming a model that fails PointModel::Validate. Thread-safe (no shared state; the models
 * are read only).
 */
ObjectFit FitObject(const Snapshot& snapshot, const Image<uint8_t>& mask,
                    const std::vector<PointModel>& models, const ObjectFitParams& params = {},
                    const CancelToken& cancel = {});

/**
 * Matches points of one object (in W, already cleaned) against every model, each standing
 * upright on `support` (z_O along its normal, the model's base on the plane):
 *  1. initial alignment: for each yaw (one for a rotationally symmetric model, else
 *     yaw_steps), the model is placed so that the centroid of the part the camera would
 *     see (z-buffered from view.X_WC) lies over the points' centroid; a symmetric model
 *     also starts 1.5 inlier distances nearer and farther along the line of sight;
 *  2. ICP (pcl::IterativeClosestPoint, points to model, point-to-plane on the nearest
 *     sample's normal) constrained to x, y and yaw on the support (PCL's WarpPointRigid3D),
 *     coarse then fine, from the icp_candidates best initial poses;
 *  3. scores (ModelFitScore; a model's near-tied poses by lower RMS); the best model wins;
 *     below min_fitness the status is no_fit (also when `models` is empty).
 * Throws std::invalid_argument naming a model that fails PointModel::Validate.
 */
ObjectFit FitObjectToPoints(const std::vector<Eigen::Vector3f>& points_W, const FitView& view,
                            const SupportPlane& support, const std::vector<PointModel>& models,
                            const ObjectFitParams& params = {}, const CancelToken& cancel = {});

}  // namespace tandem::perception

#pragma once
/**
 * @file Facets of natural objects (paper 001, section 4): depth discontinuities, surface
 * normals and mean-shift segmentation of the normal image split an organized RGB-D frame into
 * facets; each facet gets its 3D points, center of gravity, principal axes and extents
 * (section 4.2) and the actions (grasp, push, pull) that fit it, with the reason when one
 * does not.
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/camera.h"
#include "common/cancel.h"
#include "common/image.h"
#include "common/point_cloud.h"

namespace tandem::perception {

/** How surface normals are estimated (both are least-squares plane fits, section 4.1). */
enum class NormalMethod {
  /** PCA of the covariance of the valid points in a (2 r + 1)^2 pixel window (own code). */
  kPcaWindow,
  /** PCL's IntegralImageNormalEstimation (COVARIANCE_MATRIX) on the organized cloud. */
  kPclIntegralImage,
};

/** Parameters of facet detection; defaults follow paper 001 for a 640x480 Kinect-like frame. */
struct FacetParams {
  /**
   * Depth discontinuity threshold, m (> 0): a pixel whose largest depth change to any of
   * its 8 neighbours reaches it (1 um of float slack) is a discontinuity (paper: 2 cm), so a
   * 2 cm step is one and a 1 cm step is not. A pixel without depth, or next to one, is a
   * discontinuity too.
   */
  double depth_jump_m = 0.02;
  /**
   * kPcaWindow (default) reuses FacetImages' buffers; kPclIntegralImage builds a PCL cloud
   * and estimator per call (the comparison method).
   */
  NormalMethod normal_method = NormalMethod::kPcaWindow;
  /** Normal window radius, px (1..32): the plane is fitted to a (2 r + 1)^2 neighbourhood. */
  int normal_radius_px = 3;
  /**
   * Points of the window farther than this along the optical axis from the center point
   * are left out of its plane fit, m (> 0), so that normals do not bleed over a
   * discontinuity.
   */
  double normal_max_depth_diff_m = 0.02;
  /**
   * Mean shift (cv::pyrMeanShiftFiltering) runs on the overlay shrunk by this factor
   * (1, 2 or 4) for speed; the labels are then grown back to full resolution.
   */
  int mean_shift_downscale = 2;
  /**
   * Mean shift spatial window radius, px of the shrunk image (1..100); the cost grows with
   * its square (test55 at half resolution: 4 -> 37 ms, 6 -> 81 ms, same mOSD coverage).
   */
  double mean_shift_spatial_px = 4;
  /** Mean shift color window radius, in 8-bit normal-color units (1..442). */
  double mean_shift_color = 18;
  /**
   * Neighbouring pixels of the filtered image join one region while their colors differ by
   * at most this per channel, 8-bit units (0..255). A region needs a core (a shrunk pixel
   * whose 3x3 neighbourhood is all its own); thinner bands, such as where the normal window
   * straddles a crease, go to the neighbouring regions.
   */
  double region_color_tolerance = 6;
  /** Regions smaller than this (full-resolution pixels) are dropped (>= 1), as in the paper. */
  int min_facet_px = 200;
  /** At most this many facets are kept, largest first (1..65535). */
  int max_facets = 250;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/**
 * Working buffers of DetectFacets (not for display), kept in FacetImages so that a caller
 * that passes the same FacetImages back in allocates nothing per frame.
 */
struct FacetScratch {
  Image<float> points_C;                ///< 3 channels: x, y, z in the camera frame, m (z 0 = none)
  Image<float> normals_C;               ///< 3 channels: unit normal toward the camera, 0 = none
  Image<float> z_lo, z_hi;              ///< window minimum / maximum of z, m (normal windows)
  std::vector<float> line_lo, line_hi;  ///< row-pass minimum / maximum of z, and a padded row
  std::vector<double> column_sums;      ///< running window sums of the PCA normals
  ImageRgb8 small_overlay;              ///< the overlay shrunk by mean_shift_downscale
  ImageRgb8 small_filtered;             ///< its mean-shift filtered version
  Image<uint8_t> small_edges;           ///< 1 where a shrunk pixel covers an edge
  std::vector<int32_t> parent;          ///< union-find over the shrunk pixels
  Image<int32_t> full_regions;          ///< full-resolution region ids, -1 = none
  std::vector<int32_t> region_size, region_order, region_label, queue;
};

/**
 * The intermediate images of one detection, for display and tests; all of the frame's size.
 * Reused across calls when passed back in (no per-frame allocation).
 */
struct FacetImages {
  /** 255 where the pixel is a depth discontinuity (or has no depth), else 0. */
  ImageRgb8 depth_edges;  // 1 channel
  /** Camera-frame normal (x, y, z) as R, G, B: 255 (n + 1) / 2; black without a normal. */
  ImageRgb8 normals_rgb;
  /** normals_rgb with the discontinuities drawn black over it: mean shift's input. */
  ImageRgb8 overlay;
  /** The mean-shift filtered overlay (full resolution). */
  ImageRgb8 mean_shift;
  /** Facet labels: 0 = no facet, k = facet k (1-based, largest first). */
  LabelImage labels;
  FacetScratch scratch;
};

/** Wall time of each step of a detection, ms. */
struct FacetTimings {
  double edges_ms = 0;
  double normals_ms = 0;
  double overlay_ms = 0;
  double mean_shift_ms = 0;
  double regions_ms = 0;   ///< connected regions, size filter, relabelling, growing back
  double analysis_ms = 0;  ///< AnalyzeFacets (points, COG, PCA), when DetectFacets ran it
  double total_ms() const {
    return edges_ms + normals_ms + overlay_ms + mean_shift_ms + regions_ms + analysis_ms;
  }
};

/**
 * The surface objects rest on: the plane n . p + d = 0 in the world frame, n a unit normal
 * pointing up (toward the camera's side).
 */
struct SupportSurface {
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
  double d = 0;
  /** "table" (the scene's table top), "ransac" (fitted to the frame), "operator" (3 points). */
  std::string source = "table";
  /** Signed distance of p_W above the plane, m. */
  double Height(const Eigen::Vector3d& p_W) const { return n_W.dot(p_W) + d; }
};

/**
 * The support plane through three points the operator marked (paper 001, 5.1), its normal
 * oriented to have a positive component along the direction `up_W` (e.g. from the points
 * toward the camera). Throws std::invalid_argument if the points are (nearly) collinear
 * (the triangle's smallest angle under 0.5 degree, or two points within 1 mm):
 * "support points ... collinear". source is "operator".
 */
SupportSurface SupportFromPoints(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                 const Eigen::Vector3d& c_W, const Eigen::Vector3d& up_W);

/**
 * The dominant plane of the frame (RANSAC, PCL) as the support, oriented toward the camera,
 * in the world frame (X_WC applied). Returns nullopt if fewer than `min_inliers` points fit.
 */
std::optional<SupportSurface> FitSupportPlane(const OrganizedCloud& cloud_C,
                                              const Eigen::Isometry3d& X_WC,
                                              double distance_m = 0.01, int min_inliers = 2000);

/** An action the operator may choose for a facet, and why it is not offered when it is not. */
struct FacetAction {
  std::string kind;  ///< "grasp", "push" or "pull"
  bool feasible = false;
  std::string reason;  ///< empty when feasible, e.g. "9.8 cm wide: the gripper opens 8.5 cm"
};

/** One facet and its actionable information (paper 001, section 4.2), world frame W. */
struct Facet {
  int id = 0;  ///< its label in FacetImages::labels (1-based)
  int pixel_count = 0;
  /** Pixel bounding box, inclusive, and the facet's pixel centroid. */
  int u_min = 0, v_min = 0, u_max = 0, v_max = 0;
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();
  /** Valid 3D points of the facet (world), for the 3D view and the controllers. */
  std::vector<Eigen::Vector3f> points_W;
  /** Center of gravity: the mean of points_W (uniform density, section 4.2). */
  Eigen::Vector3d cog_W = Eigen::Vector3d::Zero();
  /**
   * Principal, secondary and tertiary axes (columns, unit, right-handed): eigenvectors of the
   * points' covariance by decreasing eigenvalue. The tertiary axis points toward the camera.
   */
  Eigen::Matrix3d axes_W = Eigen::Matrix3d::Identity();
  /** Extent of the points along each axis (max - min of the projections), m. */
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  /** Mean surface normal of the facet, unit, toward the camera. */
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  /** Height of the COG and of the highest point above the support plane, m. */
  double cog_height_m = 0;
  double top_height_m = 0;
  /**
   * Width across the grasp: extent of the points along the support-plane direction
   * perpendicular to the principal axis projected onto the plane, m.
   */
  double grasp_width_m = 0;
  /** The facet lies on the support itself (the table, the gravel): not an object, no actions. */
  bool is_support = false;
  std::vector<FacetAction> actions;  ///< grasp, push, pull in that order (after AssessActions)
};

/** Everything one detection produced. */
struct FacetSet {
  std::vector<Facet> facets;  ///< facets[k - 1] has id k
  SupportSurface support;
  FacetTimings timings;
};

/** Parameters of AnalyzeFacets. */
struct FacetAnalysisParams {
  /**
   * A facet whose points lie within this of the support plane, on either side (90th
   * percentile of their absolute heights), is the support itself, m (> 0).
   */
  double support_distance_m = 0.012;
  /**
   * Facets with fewer valid 3D points are left without axes (identity), extents (zero) and
   * actions (>= 3).
   */
  int min_points = 30;
};

/**
 * Detects facets in an organized frame (section 4.1): color is not used (the paper's
 * point: gravel-textured backgrounds confuse color); depth_m (0 = no reading) and the
 * intrinsics give the points. Fills `images` (reused) and returns the labels' facets,
 * analysed (AnalyzeFacets) against `support`; without a support plane, FitSupportPlane's is
 * used, and a frame with no dominant plane gets the plane z = lowest point of the
 * cloud in W (source "none"). Throws std::invalid_argument for bad params or sizes that
 * disagree with the intrinsics. Checks `cancel` between steps (returns what it has, with
 * no facets and zero labels, when cancelled). Threading: concurrent calls are safe with
 * distinct FacetImages. One thread; about 75 ms at 640x480 (facet_bench).
 */
FacetSet DetectFacets(const DepthImage& depth_m, const CameraIntrinsics& intrinsics,
                      const Eigen::Isometry3d& X_WC, const FacetParams& params, FacetImages& images,
                      const std::optional<SupportSurface>& support = {},
                      const FacetAnalysisParams& analysis = {}, const CancelToken& cancel = {});

/**
 * The actionable information of each label of `labels` (1..max): points, COG, axes,
 * extents, heights above the support and whether it is the support (section 4.2). Actions
 * are left empty (AssessActions adds them).
 */
std::vector<Facet> AnalyzeFacets(const LabelImage& labels, const DepthImage& depth_m,
                                 const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC,
                                 const SupportSurface& support,
                                 const FacetAnalysisParams& params = {});

/** What decides which actions a facet gets. */
struct FacetActionParams {
  /** Widest object the open hand takes, m: the gripper's full opening less a margin. */
  double max_grasp_width_m = 0.085;
  /** Thinnest facet worth grasping, m (a flake on the table is pushed instead). */
  double min_grasp_height_m = 0.012;
  /** Objects taller than this above the support are not grasped from above, m. */
  double max_grasp_height_m = 0.16;
  /** Push and pull need the facet at least this high above the support (fingertips hit it), m. */
  double min_push_height_m = 0.01;
};

/**
 * Reach test of an action at a facet: returns an empty string if the arm can reach its
 * launch pose, else the reason ("no IK for the launch pose above (0.62, 0.31)"). Called once
 * per action kind per facet that passed the geometric tests.
 */
using ReachCheck = std::function<std::string(const std::string& kind, const Facet& facet)>;

/**
 * Sets grasp, push and pull on every facet, each feasible or with its reason: grasp needs
 * grasp_width_m <= max_grasp_width_m and a top height within the limits; push and pull need
 * min_push_height_m; then `reach` (when given) must accept the launch pose. A support facet,
 * one entirely below the support or one without axes (too few points) gets all three
 * infeasible, with that as the reason.
 */
void AssessActions(std::vector<Facet>& facets, const FacetActionParams& params,
                   const ReachCheck& reach = {});

}  // namespace tandem::perception

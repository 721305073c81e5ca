#pragma once
/**
 * @file A table of unknown height and the objects on it in rows (paper 002, sections 4, 5.1,
 * 5.4): the table is the largest horizontal plane of an organized frame (PCL's organized
 * multi-plane segmentation), its height the mean height of its inliers; the objects are the
 * organized connected components above it under a Euclidean comparator (Trevor et al. 2013),
 * each with centroid, size, mean color and the color's name; they fall into a front and a back
 * row by their distance from the robot, and a back-row target has the nearest front-row
 * object in its way. Eq. (2) gives the neck angle for the table's height, eq. (1) the strategy.
 *
 * Plain values in, plain values out; PCL stays inside internal_table_pcl.cc.
 */

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "common/snapshot.h"

namespace tandem::perception {

/**
 * Parameters of AnalyseTable. Point counts are the paper's for the Xtion's 640x480 frame and
 * scale with the frame's pixel count (`ScaledPoints`), so a 320x240 frame keeps objects of a
 * quarter as many points.
 */
struct TableSceneParams {
  /**
   * The plane and component steps run on every stride-th pixel in both directions (point
   * counts and the cluster distance scaled to it); the table's inliers and the objects are then
   * measured on every pixel. 2 takes a 640x480 frame from ~45 ms to ~15 ms here. 1..4.
   */
  int stride = 2;

  // --- The table (section 4) ---
  /** Planes with fewer inliers (at 640x480) are not planes (PCL min_inliers). > 0. */
  int plane_min_inliers = 4000;
  /** Neighbouring normals within this angle grow one plane, deg (PCL angular threshold). */
  double plane_angular_threshold_deg = 3.0;
  /** Points within this of a plane (relative to its depth: PCL's threshold scales with z^2 at
   * 1 m) belong to it, m. */
  double plane_distance_threshold_m = 0.02;
  /** A table's normal is within this of "up", deg. */
  double max_table_tilt_deg = 12.0;
  /**
   * With a base frame, planes lower than this above the floor are not tables (the floor is
   * often the largest horizontal plane in view), m. >= 0.
   */
  double min_table_height_m = 0.3;
  /**
   * Where no base frame is known (a recorded frame, X_WC the identity), "up" is taken as the
   * camera's -y axis (cameras over a table look down at it) within this, deg; the table's own
   * normal then defines up for everything after.
   */
  double camera_up_tolerance_deg = 60.0;
  /** Integral-image normals: depth change factor and smoothing size (PCL's). */
  double normal_depth_change_factor = 0.02;
  double normal_smoothing_px = 10.0;

  // --- Objects (section 5.1) ---
  /** Neighbouring points closer than this join one object, m at 1 m depth (grows with z^2, as
   * PCL's depth-dependent comparator). > 0. */
  double cluster_distance_m = 0.01;
  /** Objects keep between these many points at 640x480 (the paper: 1500-10000). */
  int min_object_points = 1500;
  int max_object_points = 10000;
  /**
   * The counts above are as at this depth: a point at depth z counts (z / this)^2, the area it
   * stands for, so the window bounds an object's size rather than how close it is. 0 = plain
   * counts (the paper's, at its camera's distance). m, [0, 10].
   */
  double reference_depth_m = 1.0;
  /** Points lower than this above the table are the table's, m. >= 0. */
  double min_height_above_table_m = 0.012;
  /** Points higher than this above the table are ignored (not on it), m. */
  double max_height_above_table_m = 0.6;
  /** An object's footprint centroid must lie over the table's inliers' extent grown by this, m. */
  double table_margin_m = 0.03;

  // --- Rows (section 5.2, 5.4) ---
  /**
   * The objects' distances from the robot are split in two by 1-D 2-means (the split with the
   * least within-row variance); the split is two rows only when the gap between the rows is at
   * least this, m (else every object is in the front row). >= 0.
   */
  double min_row_gap_m = 0.04;

  // --- Kinds (section 5.2's voice grammar: "box", "bottle") ---
  /** An object whose top tenth is narrower than this fraction of its middle is a bottle. (0, 1]. */
  double bottle_top_ratio = 0.75;

  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

/** A count at 640x480 scaled to a frame of `pixels` pixels (at least 1). */
int ScaledPoints(int count_at_vga, long pixels);

enum class TableRow { kFront, kBack };
const char* RowName(TableRow row);

/** One object on the table (all in the table frame T unless the name says W). */
struct TableObject {
  int id = 0;  ///< 1.., in order of distance from the robot (front to back), then left to right
  TableRow row = TableRow::kFront;
  int points = 0;
  /** 3D centroid of its points (PCL's compute3DCentroid), world. */
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  /** The same in T: x forward from the robot along the table, y left, z up from the table. */
  Eigen::Vector3d centroid_T = Eigen::Vector3d::Zero();
  /** height (top above the table), length and width (the footprint's extents along its
   * principal axes, length >= width), m. */
  double height_m = 0, length_m = 0, width_m = 0;
  /** Footprint's long axis in T (unit, in the table plane). */
  Eigen::Vector2d axis_T = Eigen::Vector2d::UnitX();
  /** Distance from the robot along T's x (the row coordinate), m. */
  double forward_m = 0;
  Eigen::Vector3d mean_rgb = Eigen::Vector3d::Zero();  ///< 0..255
  std::string color;                                   ///< see ColorName
  /**
   * The footprint's centre in T, taken as deep as it is wide: the camera sees an object's front
   * and top, so its points' centroid lies nearer than its axis (a bottle's by ~2 cm). x is the
   * nearest seen point (2nd percentile) plus half the lateral extent, y the lateral middle.
   */
  Eigen::Vector2d footprint_center_T = Eigen::Vector2d::Zero();
  /** The same point at the table plane, world. */
  Eigen::Vector3d footprint_center_W = Eigen::Vector3d::Zero();
  /**
   * The lateral extent of its top tenth over that of its middle (a bottle's neck: ~0.5, a
   * box: ~1); see `kind`.
   */
  double top_width_ratio = 1;
  /** "bottle" (top_width_ratio below TableSceneParams::bottle_top_ratio) or "box". */
  std::string kind = "box";
  /** Its pixels' bounding box in the frame (x, y, width, height). */
  int bbox[4] = {0, 0, 0, 0};
};

/** What AnalyseTable found. */
struct TableScene {
  bool table_found = false;
  std::string reason;  ///< why not, when !table_found
  /** Mean z of the table's inliers in the world (the base's floor frame), m; only with a base
   * frame (`has_base_frame`). */
  std::optional<double> table_height_m;
  bool has_base_frame = false;
  int table_inliers = 0;
  /** Plane n . p + d = 0 in the world, n up (towards the camera). */
  Eigen::Vector4d plane_W = Eigen::Vector4d::Zero();
  /**
   * The table's inliers' extent in T's plane (2nd to 98th percentile of x and y): the part of
   * the top the camera saw, m. Empty when no table was found.
   */
  Eigen::AlignedBox2d seen_top_T;
  /** Camera's distance above the plane, m. */
  double camera_above_table_m = 0;
  /** Table frame T: origin the camera's foot on the plane, z the plane's normal, x the
   * optical axis projected on the plane. */
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  std::vector<TableObject> objects;
  /** Forward distance between the rows (the 2-means split), when there are two, m. */
  std::optional<double> row_split_m;
  /** Per-pixel object id (0 = none), the frame's size: for the page's segmentation view. */
  LabelImage labels;
  int planes_found = 0;
  /** Components above the table left out: fewer points than an object (at least a tenth of
   * that), more (objects touching each other join one component), or not over the table. */
  int too_small = 0, too_large = 0, off_table = 0;
  double normals_ms = 0, planes_ms = 0, objects_ms = 0, total_ms = 0;
};

/**
 * Table, objects and rows of one organized frame. `has_base_frame`: X_WC places the camera in
 * a world whose z is up and 0 at the floor under the robot (odometry and encoders); false (a
 * recorded frame) takes up from the camera (TableSceneParams::camera_up_tolerance_deg) and
 * reports no table height. Never throws for a frame without a table: table_found is false and
 * `reason` says why. Throws std::invalid_argument for invalid params or an unorganized frame.
 */
TableScene AnalyseTable(const Snapshot& snap, bool has_base_frame, const TableSceneParams& params);

/**
 * The front-row object nearest (centroid to centroid, in the table plane) to a back-row
 * target, the paper's nearest-distance search; nullopt when the target is not in the back
 * row or the front row is empty.
 */
std::optional<int> BlockingObject(const TableScene& scene, int target_id);

/** A color name for an RGB mean: red, orange, yellow, green, blue, purple, pink, brown, white,
 * gray, black (by hue, saturation and value). */
std::string ColorName(const Eigen::Vector3d& rgb);

/** Every name ColorName gives, in that order: the operator's color words. */
const std::vector<std::string>& ColorNames();

/**
 * Eq. (2)'s four parameters for the Doro head (tilt at 1.43 m, the table's near edge 0.6 m in
 * front): the rows, 0.75-1.0 m in front, fill the view at both ends of the range.
 */
struct NeckAngleParams {
  double table_min_m = 0.70, table_max_m = 1.00;
  /** Neck (head tilt) angles at those heights, rad (positive tilts down). */
  double angle_at_min_rad = 0.80, angle_at_max_rad = 0.55;
  /**
   * The tilt the table search starts from. The paper starts at the head's lowest position, to
   * find low tables; here the lowest tilt from which tables of 0.70-1.00 m in front are all in
   * view (at 1.2 rad, the joint's limit, it sees the floor before the robot and the legs of
   * a 0.8 m table, not its top).
   */
  double search_tilt_rad = 0.75;
  void Validate() const;
};

/** Eq. (2): linear interpolation, clamped to [table_min_m, table_max_m]. */
double NeckAngle(double table_height_m, const NeckAngleParams& params);

/**
 * Eq. (1): 1 below 0.77 m, 2 below 0.87 m, 3 up to 1.00 m (Algorithm 1's "T_h <= 100"; a
 * measured height is good to 1 cm, so up to 1.01 m: a 1.00 m table must not fall outside);
 * nullopt above (out of the range the strategies were made for).
 */
std::optional<int> ChooseStrategy(double table_height_m);

}  // namespace tandem::perception

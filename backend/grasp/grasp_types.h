#pragma once
/**
 * @file Grasp candidates on object models and the gripper they are made for (paper 000,
 * sec. IV: "the model includes pre-computed grasps").
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace tandem::grasp {

/**
 * A parallel-jaw grasp of one object, in the object's frame O.
 *
 * G is the gripper's tool frame, the same frame as the `gripper_tool_frame` link of
 * robots/tandem_mm, so X_WG = X_WO * X_OG is directly an IK target for that link:
 * G's +x is the approach direction (out of the palm, towards the object), +y the axis the
 * fingers close along, z = x cross y; the origin lies midway between the finger pads,
 * `GripperParams::tip_offset_m` inside the fingertips.
 */
struct GraspCandidate {
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  /** Distance between the two contacts along G's y, meters: the closed width. */
  double width_m = 0;
  /** Opening to pre-shape to before the approach, meters (<= max opening). */
  double pregrasp_opening_m = 0;
  /** Quality in [0, 1], higher is better (see GenerateGrasps). */
  double score = 0;
  /** "side" (horizontal approach around the body), "top" (from above, across the whole
   * object), "rim" (pinching the wall of an open vessel) or "edge" (pinching the outer lip
   * of an object wider than the hand, such as a plate or saucer). */
  std::string kind;

  /** Approach direction in O (G's x axis). */
  Eigen::Vector3d approach_O() const { return X_OG.linear().col(0); }
  /** Closing direction in O (G's y axis). */
  Eigen::Vector3d closing_O() const { return X_OG.linear().col(1); }
};

/**
 * Geometry of a parallel gripper in its tool frame G. Defaults: the tandem_mm gripper
 * (robots/tandem_mm/urdf/tandem_mm.urdf): fingers 55 x 12 x 24 mm, 0..90 mm opening, palm
 * 50 x 90 x 44 mm, tool frame 5 mm inside the fingertips.
 */
struct GripperParams {
  /** Largest distance between the finger pads, meters. (0, 1]. */
  double max_opening_m = 0.09;
  /** Length of the fingers beyond the palm along the approach (G's x), meters. > 0. */
  double finger_depth_m = 0.055;
  /** Finger thickness along the closing direction (G's y), meters. > 0. */
  double finger_thickness_m = 0.012;
  /** Finger width along G's z, meters (the pad is finger_depth_m x finger_width_m). > 0. */
  double finger_width_m = 0.024;
  /** The tool frame's origin lies this far inside the fingertips along -x, meters. >= 0. */
  double tip_offset_m = 0.005;
  /** Palm box behind the fingers: (along x, along y, along z), meters. All > 0. */
  Eigen::Vector3d palm_size_m{0.05, 0.09, 0.044};
  /** Coulomb friction between pads and objects: contacts must lie in the cone. > 0. */
  double friction_coefficient = 0.5;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/** How GenerateGrasps searches an object. Defaults suit table-top objects of 3-30 cm. */
struct GraspSearchParams {
  /** Spacing of the surface samples the gripper is checked against, meters. (0, 0.01]. */
  double sample_spacing_m = 0.0015;
  /** Side grasps: approach directions around the body (evenly spaced yaws). >= 1. */
  int side_yaws = 16;
  /** Side grasps: spacing of the grasp heights, meters. > 0. */
  double side_height_step_m = 0.01;
  /** Top grasps: closing directions in [0, pi). >= 1. */
  int top_yaws = 8;
  /** Rim grasps: positions around the rim. >= 1. */
  int rim_positions = 16;
  /** Rim grasps: tilts of the approach from vertical towards the axis, degrees, [0, 90). */
  std::vector<double> rim_tilts_deg = {0.0, 22.5, 45.0, 67.5};
  /** Edge grasps: positions around the outer edge. >= 1. */
  int edge_positions = 16;
  /** Edge grasps: tilts of the approach below horizontal (from outside, towards the axis),
   * degrees, [0, 90). */
  std::vector<double> edge_tilts_deg = {30.0, 37.5, 45.0};
  /** Edge grasps: pre-grasp clearance on each side of the lip, meters (the lower finger
   * slides into the low gap between lip and support, so less than pregrasp_clearance_m).
   * >= 0. */
  double edge_clearance_m = 0.002;
  /** Pre-grasp opening = closed width + 2 x this (capped at the max opening), meters. */
  double pregrasp_clearance_m = 0.01;
  /** Closed width must stay below max opening - 2 x this, meters. >= 0. */
  double min_clearance_m = 0.002;
  /** The gripper must stay this far above the support plane z_O = 0, meters. >= 0. */
  double support_clearance_m = 0.003;
  /** Most grasps kept per kind (best first). >= 1. */
  int max_per_kind = 24;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/** Everything GenerateGrasps depends on (and so everything a cached result is keyed by). */
struct GraspParams {
  GripperParams gripper;
  GraspSearchParams search;
  /** Seed of the surface sampling. */
  uint64_t seed = 1;

  void Validate() const {
    gripper.Validate();
    search.Validate();
  }
};

}  // namespace tandem::grasp

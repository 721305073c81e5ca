#pragma once
/**
 * @file Paper 001's grasp repeatability experiment (section 5.3) in physics: natural objects
 * grasped again and again from one fixed pose with the compliant grasp, the target taken
 * from the known pose (ground truth) and then with an injected perception error; success =
 * lifted and dropped in the bin. `tandem grasp-trials` (app/grasp_trials_command.cc) runs it.
 */

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "common/snapshot.h"
#include "scene/world.h"
#include "task/compliant_action.h"

namespace tandem::experiment {

using task::CompliantOutcome;
using task::CompliantRequest;

/** What the experiment runs. */
struct GraspTrialsParams {
  /** Scene file of the fixed-base arm (its table, robot); its objects are replaced. */
  std::string scene_path;
  /**
   * The table top is moved to this height, m: tandem_arm reaches palm-down poses above a
   * table 0.24 m under its shoulder, not above arm_table.json's 0.75 m (0.09 m under it).
   */
  double table_top_m = 0.60;
  /** The objects, "natural:<kind>?seed=<n>[&size_m=<s>]" (scene/natural_objects.h). */
  std::vector<std::string> object_uris = {"natural:rock?seed=1", "natural:rock?seed=2",
                                          "natural:rock?seed=3", "natural:brick?seed=4",
                                          "natural:wood?seed=5"};
  /** Grasps per object and condition (>= 1). */
  int grasps_per_object = 5;
  /**
   * The fixed pose: where on the table (world x, y, m) and the yaw, rad. Off the table's
   * middle strip, which the arm at home hides from its camera.
   */
  Eigen::Vector2d object_xy_W{0.55, 0.20};
  double object_yaw_rad = 0.4;
  /** Injected error: position offset in [min, max] m in a random direction, axis turned +-. */
  double error_min_m = 0.01;
  double error_max_m = 0.02;
  double axis_error_deg = 5;
  /** Also run the condition with error. */
  bool with_error = true;
  uint64_t seed = 1;
  /**
   * Targets from the simulator's truth (GroundTruthGrasp; `--oracle`, printed as ground
   * truth). Default: from perception, as the page's facet grasp: before each grasp the arm's
   * camera takes a snapshot (Kinect noise), facets are detected, and the simulated operator
   * picks the facet lying most on the object; its COG, principal axis, top height and width
   * and the frame's support plane are the target.
   */
  bool oracle = false;
  std::string egl_platform = "auto";
};

/** One grasp of the experiment. */
struct GraspTrial {
  std::string object;
  int trial = 0;
  bool with_error = false;
  double position_error_m = 0;
  double axis_error_rad = 0;
  /** "ground truth", or "facet <id> (<n> px on the object)" the target came from. */
  std::string target_source;
  CompliantOutcome outcome;
  /** Lifted and dropped in the bin. */
  bool success = false;
};

/** Every trial, and the counts per condition. */
struct GraspTrialsResult {
  std::vector<GraspTrial> trials;
  int exact_successes = 0, exact_trials = 0;
  int error_successes = 0, error_trials = 0;
};

/**
 * The scene of the compliant experiments: `arm_table` with its table top moved to
 * table_top_m (objects on it moved with it) and a bin on the table beside the objects.
 */
scene::Scene CompliantArmScene(scene::Scene arm_table, double table_top_m);
/** Where a grasp over CompliantArmScene's bin drops (the tool frame, world, m). */
Eigen::Vector3d CompliantArmDropPoint(const scene::Scene& scene);
/**
 * The ground truth a perfect perception would give for object i at X_WO: its top-face center
 * and its principal axis (PCA of the mesh's vertices in the table plane), the table's plane.
 */
CompliantRequest GroundTruthGrasp(const scene::Scene& scene, int i, const Eigen::Isometry3d& X_WO);
/**
 * The target from perception: facets of `snap` (DetectFacets, the frame's own support plane),
 * the operator's choice the non-support facet with the most pixels of `label` (the operator
 * sees the object). nullopt, with `why`, when no facet lies on it.
 */
std::optional<CompliantRequest> FacetGrasp(const Snapshot& snap, uint16_t label, std::string* why,
                                           std::string* source);

/**
 * Runs the experiment. Throws std::invalid_argument for a bad parameter or object URI, and
 * std::runtime_error when the scene cannot be loaded.
 */
GraspTrialsResult RunGraspTrials(const GraspTrialsParams& params, const CancelToken& cancel = {});
}  // namespace tandem::experiment

#pragma once
/**
 * @file Paper 000's first experiment (sec. VI-B, Fig. 6) in simulation: several scenes with
 * the eight household objects; in each, every object is selected interactively by a simulated
 * operator on a snapshot of the robot's head camera (rectangle from the label image's box
 * with a few pixels of jitter, then strokes at the largest error region until IoU >= 0.9 or 5
 * strokes), its mask fitted to an object model, and the fitted model's grasps picked in a
 * fresh physics world of that scene. Success is paper 000's: "the fraction of times the arm
 * was able to physically pick up the object" (lifted, judged by physics).
 */

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "perception/object_fitter.h"
#include "perception/segmentation_types.h"
#include "perception/simulated_operator.h"
#include "scene/world.h"
#include "sensor/simulated_camera.h"
#include "task/pick_runner.h"

namespace tandem::experiment {

using task::PickRunnerParams;

/** How a generated scene arranges the objects (GenerateExperimentScenes). */
enum class LayoutKind {
  kDefault,   ///< the base scene as it is
  kClose,     ///< two rows packed with 1-2 cm between neighbours (paper 000's Scene 2)
  kOccluded,  ///< the tallest objects in front, each hiding part of one behind it
  kRandom,    ///< anywhere in the band, at least 1 cm apart, random yaws
};

/** "default", "close", "occluded", "random". */
const char* LayoutKindName(LayoutKind kind);

/** Where GenerateExperimentScenes may put objects, in the table frame T. Meters. */
struct ExperimentLayoutParams {
  /** Band of the table (T's x towards the far side) the objects' centres stay in. */
  double min_x_m = -0.30;
  double max_x_m = 0.02;
  /** |T's y| of any object footprint stays below this. */
  double max_abs_y_m = 0.45;
  /** Gap between footprints (circles around each mesh's vertical axis) in close rows. */
  double close_gap_m = 0.015;
  /** Smallest gap between footprints in the other layouts. */
  double min_gap_m = 0.01;
};

/** One scene of the experiment. */
struct ExperimentScene {
  std::string name;  ///< "s1-default", "s2-close", ...
  LayoutKind kind = LayoutKind::kDefault;
  scene::Scene scene;  ///< as generated (SceneExperiment settles it in physics before use)
};

/**
 * `count` scenes of the objects of `base`: scene 1 is `base` itself, then close, occluded and
 * random layouts in turn; object order and yaws, and the random layouts, are drawn from
 * `seed` (deterministic). Footprints never overlap. Throws std::invalid_argument when count is
 * not in [1, 100] or the objects do not fit the band.
 */
std::vector<ExperimentScene> GenerateExperimentScenes(const scene::Scene& base, int count,
                                                      uint64_t seed,
                                                      const ExperimentLayoutParams& params = {});

/** Parameters of RunExperiment. */
struct ExperimentParams {
  /** The scene whose objects, table and robot the experiment uses; empty = the default. */
  std::filesystem::path base_scene;
  int scenes = 3;     ///< [1, 100]
  uint64_t seed = 1;  ///< layouts, rectangle jitter, depth noise
  /** Objects to select and pick (names in the base scene); empty = all. */
  std::vector<std::string> objects;
  /** The simulated operator (defaults: paper 000's protocol as issue 4 words it). */
  perception::SimulatedOperatorParams operator_params;
  /** Segmentation cues; color+range is what the operator page uses with depth. */
  perception::SegmentationMode mode = perception::SegmentationMode::kColorRange;
  perception::ObjectFitParams fit;
  ExperimentLayoutParams layout;
  sensor::RgbdCameraParams camera = sensor::RgbdCameraParams::Kinect();
  bool depth_noise = true;
  std::string egl_platform = "auto";
  /** Grasp files (ObjectDatabase and PickRunner); empty = <temp>/tandem-grasps. */
  std::filesystem::path grasp_cache_dir;
  /**
   * Folder the settled scenes are written to as scene files (each one can be replayed with
   * `tandem pick --scene` / `tandem snapshot --scene`); empty = a fresh temporary folder.
   */
  std::filesystem::path scene_dir;
  /**
   * Executed grasps per trial: 1 = paper 000's protocol (a failed pick is a failed trial; the
   * operator would select again). More: a lift judged failed lets go and tries the fitted
   * model's next grasp from the same fit. Grasps whose approach cannot be planned do not
   * count. >= 1.
   */
  int max_executed_grasps = 1;
  /**
   * When the arm reaches none of the fitted grasps from where the base stands, drive the base
   * to where the object can be grasped (PickRunner::Drive with reach_object) and try again.
   */
  bool drive_if_needed = true;
  /**
   * Plan on the simulator's true scene instead of the trial's world model (the figures before
   * issue 12; printed as "planned on the truth"). Default: the robot plans only on what it
   * perceived (the snapshot's support, the fit, the rest as occupancy).
   */
  bool plan_on_truth = false;
  /** Trials run at once (each its own physics world), [1, 16]. */
  int jobs = 2;
  PickRunnerParams pick;
};

/** How the simulated operator's selection went. */
struct SelectionEffort {
  perception::PixelRect rect;
  int strokes = 0;
  std::vector<double> iou_trace;  ///< after the rectangle, then after each stroke
  double iou = 0;                 ///< reached (the last of iou_trace)
  bool reached = false;           ///< iou >= the target
  std::string status;             ///< the last segmentation's status ("ok", "empty", ...)
  int truth_px = 0;               ///< visible pixels of the object in the label image
  double segment_ms = 0;          ///< wall time of all segmentations
};

/** One PickRunner::Run of a trial: a fitted grasp tried. */
struct PickAttempt {
  int grasp = -1;    ///< index into the fitted model's grasps (best first)
  std::string kind;  ///< the grasp's kind ("rim", "side", ...)
  task::PickStatus status = task::PickStatus::kInvalidRequest;
  bool executed = false;  ///< the arm moved (the pre-grasp ran)
  bool after_drive = false;
  double wall_s = 0;
};

/** One object in one scene. */
struct ExperimentTrial {
  int scene_index = 0;
  std::string scene;
  std::string object;
  bool visible = false;  ///< any pixel of the object in the snapshot
  SelectionEffort selection;
  /** Fit: "ok", "no_fit", or "not_run" (not visible). */
  std::string fit_status = "not_run";
  std::string fit_model;
  bool model_correct = false;  ///< the fitted model is the object's own mesh
  double fitness = 0;
  double position_error_m = -1;  ///< |fitted - true| origin of O, m; -1 without a fit
  double fit_ms = 0;
  /**
   * "success", "unreachable" (no fitted grasp could be planned), "no_fit", "not_visible",
   * or PickOutcome::status of the last executed grasp.
   */
  std::string status;
  bool lifted = false;  ///< paper 000's success
  bool placed = false;
  int grasps_planned = 0;   ///< fitted grasps tried (Run calls)
  int grasps_executed = 0;  ///< of those, executed in physics
  /** PickRunner::Drive's status when the base had to drive; nullopt = no drive. */
  std::optional<task::DriveStatus> drive_status;
  double drive_distance_m = 0;
  int minor_collisions = 0;
  int major_collisions = 0;
  std::string reason;
  std::vector<PickAttempt> attempts;
  std::optional<task::PickOutcome> pick;  ///< the last pick's outcome; none when no pick ran
  double pick_wall_s = 0;
  double wall_s = 0;
};

/** A settled scene as used. */
struct ExperimentSceneRecord {
  std::string name;
  LayoutKind kind = LayoutKind::kDefault;
  std::filesystem::path file;  ///< the settled scene file
  /** Objects that moved more than 1 cm or toppled while settling (before any snapshot). */
  std::vector<std::string> unsettled;
};

/** Everything a run measured. */
struct ExperimentResult {
  ExperimentParams params;
  std::vector<ExperimentSceneRecord> scenes;
  std::vector<ExperimentTrial> trials;  ///< scene by scene, objects in the scene's order
  double wall_s = 0;
};

/**
 * Runs the experiment (see the file comment). Per scene: the generated scene settles in a
 * SimWorld and is written as a scene file; the file read back is what the robot's head
 * camera (sensor::HeadCamera, the sensor `tandem snapshot` uses) sees from home, so the
 * snapshot shows the physics state; per object: a snapshot (depth
 * noise seeded by seed, scene and object), the truth mask = the object's label, the simulated
 * selection (perception::SimulateSelection), perception::FitObject over the base scene's
 * grasp::ObjectDatabase, then the fitted model's grasps X_WO X_OG best first as explicit grasps to
 * a fresh PickRunner of the settled scene until one lifts, max_executed_grasps were
 * executed, or none is left. `progress` (may be empty) gets each finished trial, on the
 * thread that ran it, one at a time. Polls `cancel` between trials.
 * Throws std::invalid_argument for bad params or an unknown object name (naming it) and
 * std::runtime_error for a broken renderer.
 */
ExperimentResult RunExperiment(const ExperimentParams& params,
                               const std::function<void(const ExperimentTrial&)>& progress = {},
                               const CancelToken& cancel = {});

/** Paper 000's Fig. 6 as text: success per object, per scene, and the selection effort. */
std::string ExperimentTables(const ExperimentResult& result);

/** A run's counts over a set of trials (per object, per scene, all), as the tables show them. */
struct ExperimentTally {
  int n = 0, lifted = 0, placed = 0, unreachable = 0, no_fit = 0, hidden = 0, wrong_model = 0;
  int drove = 0;
  int strokes = 0, reached = 0;
  /** Sums over trials (divide by n): IoU after the rectangle, final IoU, times. */
  double iou_rect = 0, iou = 0, segment_ms = 0, fit_ms = 0, pick_s = 0;
  void Add(const ExperimentTrial& trial);
};

/** A run's tallies: per object, per scene (by name) and over all trials. */
struct ExperimentTallies {
  std::map<std::string, ExperimentTally> by_object, by_scene;
  ExperimentTally all;
};
ExperimentTallies TallyTrials(const ExperimentResult& result);

/** Object names in the order of the run's trials (first appearance). */
std::vector<std::string> ObjectOrder(const ExperimentResult& result);

}  // namespace tandem::experiment

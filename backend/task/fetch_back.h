#pragma once
/**
 * @file Paper 002's fetch from the back row (sections 4, 5.1, 5.4, Algorithm 1) on the robot's
 * own perception: the head starts at its search tilt and the table's height is measured; the
 * neck goes to eq. (2)'s angle and the table is segmented into rows of objects; the target is
 * found by what the operator said (row, color, kind); the strategy comes from eq. (1) or the
 * operator:
 *   1. drive up to the table (Fig. 7a: the back row is beyond the arm's reach from where the
 *      robot looked) and rotate the base so the arm faces the target, top grasp at the centroid
 *      plus the interpolated z offset;
 *   2. side grasp the front object that blocks the target and put it on a free place at the
 *      table's near edge, then side grasp the target as first segmented;
 *   3. as 2 for a target the camera cannot see (the operator names the front object it stands
 *      behind): after the removal the table is segmented again and the target is the back
 *      object on the removed object's line of sight.
 * Every motion is a PickRunner call (planned on a planning world built from the segmentation,
 * run in physics, cancelled within one tick); the outcome is judged by physics: the target
 * lifted, and the robot's contacts with the table and other objects (minor collisions) and the
 * objects it knocked over (major ones), the paper's collision count.
 */

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "common/snapshot.h"
#include "perception/table_scene.h"
#include "task/pick_runner.h"
#include "task/planning_world.h"

namespace tandem::task {

/** An object as the operator names it: "back row red bottle". Empty fields match anything. */
struct ObjectQuery {
  std::optional<perception::TableRow> row;
  std::string color;  ///< perception::ColorName's words
  std::string kind;   ///< "box" or "bottle"
  bool Matches(const perception::TableObject& o) const;
  /** "back red bottle", "front box", "any object". */
  std::string Describe() const;
};

/**
 * Parses "back_red_bottle", "back red bottle", "front_box", "red": words in any order, each a
 * row (front, back), a color of ColorName or a kind (box, bottle). nullopt and *error naming
 * the word for anything else or an empty query.
 */
std::optional<ObjectQuery> ParseObjectQuery(const std::string& text, std::string* error);

/** What the operator asked for. */
struct FetchRequest {
  /** The object to fetch (strategy 3: what it is expected to be; may be empty, any object). */
  ObjectQuery target;
  /**
   * The front object the target stands behind: required for strategy 3 when the camera cannot
   * see the target (the operator names what hides it); ignored otherwise.
   */
  std::optional<ObjectQuery> behind;
  /** 1, 2 or 3; none = eq. (1) from the measured table height. */
  std::optional<int> strategy;
  /** Seed of the picks' planning (PickRequest::seed). */
  uint64_t seed = 0;
};

/** Tuning of FetchBack. */
struct FetchParams {
  perception::TableSceneParams table;
  /** Eq. (2) and the search tilt. */
  perception::NeckAngleParams neck;
  /**
   * Strategy 1's top grasp: the tool centre goes to the target's centroid plus a z offset
   * interpolated between these at the neck's table_min_m and table_max_m (the paper's linear
   * interpolation against segmentation errors), kept between `top_min_depth_m` and the
   * fingers' length below the seen top, m.
   */
  double top_offset_at_min_m = 0.04, top_offset_at_max_m = 0.06;
  double top_min_depth_m = 0.015;
  /** Usable finger length below the palm for a top grasp (the palm stays above the top), m. */
  double finger_reach_m = 0.045;
  /** Side grasps: the tool centre at this fraction of the object's seen height. (0, 1). */
  double side_height_fraction = 0.55;
  /** Lowest side grasp above the table (fingers clear of it), m. */
  double side_min_height_m = 0.04;
  /** Pre-grasp opening of the hand, m (<= the hand's maximum). */
  double opening_m = 0.095;
  /**
   * Free places for the removed object: on a line this far in from the seen table's near edge,
   * every `place_step_m` along it, at least `place_clearance_m` (centre to centre, less the
   * objects' half sizes) from every seen object and `corridor_m` sideways from the target (not
   * back in its way), m.
   */
  double place_edge_margin_m = 0.10;
  double place_step_m = 0.04;
  double place_clearance_m = 0.05;
  double corridor_m = 0.12;
  /** Strategy 3: the target is the back object within this sideways of the removed object, m. */
  double line_of_sight_m = 0.08;
  /**
   * Strategy 1's approach: the base drives straight ahead until its front (base_front_m ahead of
   * its centre: the Doro's) is table_standoff_m from the seen table's near edge, at most
   * max_approach_m, m.
   */
  double base_front_m = 0.28;
  double table_standoff_m = 0.05;
  double max_approach_m = 0.6;
  /** Collision bodies of the planning world: the table's solid below its plane, m. */
  double table_thickness_m = 0.04;
  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

/** How a fetch ended. */
enum class FetchStatus {
  kSuccess,         ///< "success": the target lifted (the paper's success)
  kNoTable,         ///< "no_table": no table in the search frame
  kOutOfRange,      ///< "out_of_range": eq. (1) has no strategy for the table's height
  kTargetNotFound,  ///< "target_not_found": nothing seen matches (or, strategy 3, behind)
  kRemovalFailed,   ///< "removal_failed": the blocking object could not be moved away
  kPickFailed,      ///< "pick_failed": the target was not lifted
  kCancelled,       ///< "cancelled"
  kInvalidRequest,  ///< "invalid_request": the field in the reason
};
const char* StatusName(FetchStatus status);

/**
 * One stage of a fetch: "search", "neck", "select", then "approach" and "rotate" (strategy 1)
 * or "remove" (2, 3) and "resegment" (3), then "pick".
 */
struct FetchStage {
  std::string name;
  PhaseStatus status = PhaseStatus::kSkipped;
  std::string reason;
  double wall_s = 0;
  double sim_time_s = 0;
};

/** A fetch's outcome. */
struct FetchOutcome {
  FetchStatus status = FetchStatus::kInvalidRequest;
  std::string reason;
  std::optional<double> table_height_m;
  int table_inliers = 0;
  double search_tilt_rad = 0;
  std::optional<double> neck_angle_rad;
  /** The strategy run, and whether eq. (1) chose it. */
  int strategy = 0;
  bool strategy_auto = false;
  /** What the neck frame's segmentation found (the page's view), and after a removal. */
  perception::TableScene scene;
  std::optional<perception::TableScene> rescene;
  /** Ids in `scene` (rescene for strategy 3's target) of the target and its blocker; 0 = none. */
  int target_id = 0;
  int blocker_id = 0;
  /** The removal of the blocker and the pick of the target, when they ran. */
  std::optional<PickOutcome> removal;
  std::optional<PickOutcome> pick;
  std::optional<DriveOutcome> approach;
  std::optional<DriveOutcome> rotate;
  /**
   * The target lifted (physics), and then put back down where it stood (the paper's robot
   * carries it to the user; here there is no user to hand it to).
   */
  bool lifted = false;
  bool placed = false;
  /** The true object lifted, as the judge names it (empty when none): for scoring only. */
  std::string object;
  /** Robot contacts with the table or non-target objects over the whole fetch (minor). */
  std::vector<MinorCollision> minor_collisions;
  /** Objects that toppled or fell off the table during the fetch (major). */
  std::vector<std::string> major_collisions;
  std::vector<FetchStage> stages;
  double sim_time_s = 0;
  double wall_s = 0;
  bool success() const { return status == FetchStatus::kSuccess; }
  /** The paper's collision count: minor and major together. */
  int collisions() const {
    return static_cast<int>(minor_collisions.size() + major_collisions.size());
  }
};

/** Progress of a fetch: the stage, its index in the run and the motion's own progress. */
struct FetchProgress {
  std::string stage;
  int stage_index = 0;  ///< 0-based, of the stages this strategy runs
  int stage_count = 0;
  int strategy = 0;     ///< once chosen (after "select"); 0 before
  PickProgress motion;  ///< the pick, drive or head motion within the stage
};

/**
 * The stages a fetch runs with the strategy it asks for (none: the longest, strategy 3's);
 * FetchOutcome::stages names those that ran.
 */
std::vector<std::string> FetchStages(const FetchRequest& request);

/**
 * A frame of the robot's head camera taken with the robot at joint positions q (encoders): the
 * workstation's camera, or an experiment's simulated sensor. nullopt when no frame came.
 */
using FrameSource = std::function<std::optional<Snapshot>(const std::vector<double>& q)>;

/**
 * The planning world of a segmented table: the seen top as the table (no legs), each object a
 * box of its seen size at its footprint centre along its footprint axis (name "perceived_<id>",
 * model "segmented_box"), ids the segmentation's. `robot` is the robot's placement.
 */
PlanningWorld PlanningWorldFromTable(const perception::TableScene& scene,
                                     const scene::RobotPlacement& robot,
                                     double table_thickness_m = 0.04);

/**
 * Runs fetches over a PickRunner (which must outlive it) and a frame source. Run checks
 * `cancel` within every motion (the robot stops within one tick) and between stages; not
 * thread-safe (one thread runs it, others cancel through the token).
 */
class FetchBack {
 public:
  /** Throws std::invalid_argument for bad params or an empty frame source. */
  FetchBack(PickRunner& runner, FrameSource frames, const FetchParams& params = {});
  FetchOutcome Run(const FetchRequest& request, const CancelToken& cancel = {},
                   const std::function<void(const FetchProgress&)>& progress = {});
  const FetchParams& params() const { return params_; }

 private:
  PickRunner& runner_;
  FrameSource frames_;
  FetchParams params_;
};

}  // namespace tandem::task

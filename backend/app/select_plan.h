#pragma once
/**
 * @file `tandem select --plan` (issue 12, item 5): a recorded frame plans too. The frame is
 * levelled on its dominant plane (a PCD has no world), the fit and everything else seen go
 * into a world model, and the fixed arm (tandem_arm) plans a collision-free grasp of the fitted
 * object against that world model alone. No simulator runs.
 */

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/snapshot.h"
#include "grasp/object_database.h"
#include "perception/object_fitter.h"

namespace tandem::app {

/** The arm's table height in its own frame: its base stands this far below the support. */
constexpr double kArmTableHeight_m = 0.60;

/**
 * A world for a frame that has none (X_WC identity, as a PCD reads): z along the dominant
 * plane's normal (toward the camera) with the plane at z = kArmTableHeight_m, x along the
 * camera's view projected on it. nullopt when the frame has no plane (too few inliers).
 */
std::optional<Eigen::Isometry3d> LevelledCamera(const Snapshot& frame);

/** Where the arm's base stands: x, y, z (m) and yaw (rad) in the frame's world. */
struct ArmPose {
  double x_m = 0, y_m = 0, z_m = 0, yaw_rad = 0;
};

/**
 * Builds the world model of `frame` (its X_WC levelled), adds `fit` (ok; of db's model) and
 * plans the arm's grasp: each of the model's grasps at the fit, best first, until one plans
 * (pre-grasp, approach, lift). The arm stands at `pose`, or by default behind the support's
 * hull edge nearest the camera (0.55 m from the object, at least 0.10 m behind the edge),
 * facing it. Returns the plan's JSON
 * ("status": "planned" or why not). Throws std::runtime_error when the frame shows no support.
 */
nlohmann::json PlanSelectedGrasp(const Snapshot& frame, const perception::ObjectFit& fit,
                                 const grasp::ObjectDatabase& db,
                                 const std::optional<ArmPose>& pose);

}  // namespace tandem::app

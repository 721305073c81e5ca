#pragma once
/**
 * @file The seam between selection and model fitting (issue 3, item 2): what a fitter returns
 * for a selection's mask, and the hook the app connects to perception's fitter.
 */

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "common/image.h"
#include "sensor/snapshot.h"

namespace tandem::app {

/** A grasp of the fitted model in the world (as the fitter returns it). */
struct SelectionGrasp {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< gripper frame G in world W
  Eigen::Vector3d approach_W = Eigen::Vector3d::UnitZ();   ///< unit approach direction in W
  double width_m = 0;                                      ///< gripper opening
  double score = 0;                                        ///< higher is better
};

/** The object model fitted to a selection's 3D points. */
struct SelectionFit {
  std::string status;  ///< "ok", "no_fit" (no model fits well enough), "error"
  std::string model;   ///< model name in the object database; empty without a fit
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< model frame O in world W
  double fitness = 0;                                      ///< fit score, higher is better
  std::vector<SelectionGrasp> grasps;                      ///< the model's grasps, in W
  std::string message;                                     ///< why, when status is not "ok"
};

/**
 * Fits an object model to the pixels of `mask` (255 = object, the snapshot's size) using the
 * snapshot's organized cloud and X_WC. Runs on the selection worker after every segmentation
 * with status ok; must poll `cancel` (a newer request on the selection fires it) and may then
 * return anything (the answer is superseded). nullopt = no fit attempted (the answer's `fit`
 * is null). An exception becomes fit {status: "error", message}. Must be thread-safe: two
 * selections may fit at once.
 * TODO(lead): connect to perception::FitObject + the grasp DB when backend/perception/
 * object_fitter.h lands (RegisterSelectionRoutes takes the hook).
 */
using FitHook = std::function<std::optional<SelectionFit>(
    const sensor::Snapshot& snapshot, const Image<uint8_t>& mask, const CancelToken& cancel)>;

}  // namespace tandem::app

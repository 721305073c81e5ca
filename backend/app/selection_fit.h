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
#include "common/snapshot.h"

namespace tandem::app {

/** A grasp of the fitted model in the world (as the fitter returns it). */
struct SelectionGrasp {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< gripper frame G in world W
  Eigen::Vector3d approach_W = Eigen::Vector3d::UnitZ();   ///< unit approach direction in W
  double width_m = 0;                                      ///< gripper opening
  double score = 0;                                        ///< higher is better
  std::string kind;  ///< "side", "top", "rim", "edge" (grasp::GraspCandidate::kind)
};

/** The object model fitted to a selection's 3D points. */
struct SelectionFit {
  /**
   * "ok", "no_fit" (no model fits well enough), "error", or "pending": SelectionService
   * answers before the fit; it then runs in the background (the other fields are empty).
   */
  std::string status;
  std::string model;  ///< model name in the object database; empty without a fit
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< model frame O in world W
  double fitness = 0;                                      ///< fit score, higher is better
  std::vector<SelectionGrasp> grasps;                      ///< the model's grasps, in W
  std::string message;                                     ///< why, when status is not "ok"
  double fit_ms = 0;  ///< wall-clock time of the FitHook call; 0 while pending
};

/**
 * Fits an object model to the pixels of `mask` (255 = object, the snapshot's size) using the
 * snapshot's organized cloud and X_WC. SelectionService calls it on its fit pool after every
 * segmentation with status ok, once the answer (with fit "pending") has been returned; must
 * poll `cancel` (a newer request on the selection fires it) and may then return anything (the
 * result is dropped). nullopt = no fit attempted (the answer's `fit`
 * is null). An exception becomes fit {status: "error", message}. Must be thread-safe: two
 * selections may fit at once. app/selection_fitter.h makes one over perception::FitObject and
 * the object database of the workstation's scene (MakeSceneFitHook).
 */
using FitHook = std::function<std::optional<SelectionFit>(
    const Snapshot& snapshot, const Image<uint8_t>& mask, const CancelToken& cancel)>;

}  // namespace tandem::app

#pragma once
/**
 * @file Fitting an object from its outline alone (issue 12, item 4): glass gives a
 * Kinect-like sensor almost no depth, but the operator's selection still outlines it and it
 * stands on the support. The lowest row of the mask is where the object's base meets the
 * support plane: the ray through it fixes the base's nearest edge on the plane, each model is
 * stood there upright, and its projected silhouette is scored against the mask (IoU) over a
 * small search of position and yaw. No depth under the mask is needed.
 */

#include <vector>

#include "common/image.h"
#include "common/snapshot.h"
#include "perception/object_fitter.h"
#include "perception/point_model.h"

namespace tandem::perception {

/** Tuning of FitSilhouette. */
struct SilhouetteFitParams {
  /** Best IoU below this = no_fit. (0, 1]. */
  double min_iou = 0.70;
  /** Search of the base's position around the first guess, +- this on the plane, m (> 0). */
  double search_m = 0.03;
  /** Yaws tried per model without rotational symmetry. >= 1. */
  int yaw_steps = 12;
  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

/**
 * The models stood on `support` where the mask's base meets it, scored by silhouette IoU
 * (ModelFitScore::fitness = IoU; inlier_fraction and coverage are the IoU too). Status ok when
 * the best IoU reaches min_iou. Throws std::invalid_argument for a mask of the wrong size or an
 * empty one.
 */
ObjectFit FitSilhouette(const Snapshot& snapshot, const Image<uint8_t>& mask,
                        const SupportPlane& support, const std::vector<PointModel>& models,
                        const SilhouetteFitParams& params = {});

/**
 * The IoU of `model` at X_WO, its surface samples projected into the snapshot's camera (each
 * splatted to its 3x3 neighbourhood), with the mask. For tests and diagnostics.
 */
double SilhouetteIou(const Snapshot& snapshot, const Image<uint8_t>& mask, const PointModel& model,
                     const Eigen::Isometry3d& X_WO);

}  // namespace tandem::perception

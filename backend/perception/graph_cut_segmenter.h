#pragma once
/**
 * @file Interactive object selection by graph cut on color and range (paper 000, section V,
 * eqs. (1)-(8)): a rectangle around the object, optional foreground/background strokes.
 */

#include <memory>
#include <optional>

#include "common/cancel.h"
#include "common/image.h"
#include "perception/segmentation_params.h"
#include "perception/segmentation_types.h"

namespace tandem::perception {

/**
 * Segments one image (color, optionally registered depth) again and again as the operator
 * adds strokes. Energy: eq. (1) with the regional term of eq. (4) (color GMMs, eq. (2), and
 * depth histograms, eq. (3)) and the boundary term of eq. (8) (eqs. (5), (7)) on the
 * 8-neighbourhood, minimised exactly by max-flow over the rectangle plus a one-pixel ring.
 * A new rectangle or mode runs GrabCut-style iterations (coarse to fine); a request with the
 * same rectangle and mode but other strokes is a refinement: it keeps the models, the graph
 * and its flow, changes only the stroke pixels' terminal links and pushes the extra flow.
 * Pixels without valid depth (0) take part through their color term only.
 *
 * Not thread-safe: one request at a time per session. Cancelling a request (CancelToken) is
 * safe at any point; the session stays usable.
 */
class SegmentationSession {
 public:
  /**
   * `color`: 3-channel RGB. `depth_m`: empty, or 1-channel meters of the color's size (0 = no
   * reading). Throws std::invalid_argument naming the field for a wrong size or channel count
   * or out-of-range params.
   */
  SegmentationSession(ImageRgb8 color, DepthImage depth_m = {}, SegmentationParams params = {});
  ~SegmentationSession();
  SegmentationSession(SegmentationSession&&) noexcept;
  SegmentationSession& operator=(SegmentationSession&&) noexcept;

  /**
   * Segments for `request`. Throws std::invalid_argument naming the field when the rectangle
   * is empty or leaves the image, a stroke point lies outside the image, a radius is negative
   * or a range mode is asked for without depth. Expected outcomes come back as the status:
   * kCancelled (mask = the previous complete mask, or all 0), kNoBackground, kEmpty.
   */
  SegmentationResult Segment(const SegmentationRequest& request, const CancelToken& cancel = {});
  /**
   * With params.defer_refine_model_iterations: the model iterations the last refinement left
   * (re-learn the models from its labels, cut again), and the mask after them; nullopt when
   * none is pending (no refinement since, or already polished). Segment() runs a pending one
   * first, so a caller that never polishes gets the same masks one request later.
   */
  std::optional<SegmentationResult> Polish(const CancelToken& cancel = {});
  /** True while a refinement's model iterations wait for Polish(). */
  bool polish_pending() const;

  const ImageRgb8& color() const;
  const DepthImage& depth_m() const;
  const SegmentationParams& params() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/** A fresh session's first Segment(): for one-off requests (CLI). Same errors. */
SegmentationResult SegmentImage(const ImageRgb8& color, const DepthImage& depth_m,
                                const SegmentationRequest& request,
                                const SegmentationParams& params = {},
                                const CancelToken& cancel = {});

/** Throws std::invalid_argument naming the first field of `params` out of its range. */
void ValidateParams(const SegmentationParams& params);

}  // namespace tandem::perception

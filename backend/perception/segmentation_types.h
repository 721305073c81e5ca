#pragma once
/** @file Plain input and output values of interactive object selection (paper 000, sec. V). */

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/image.h"

namespace tandem::perception {

/** An axis-aligned pixel rectangle: columns [x, x + width), rows [y, y + height). */
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/** What a stroke marks. */
enum class StrokeLabel { kForeground, kBackground };

/**
 * A brush stroke: a polyline of pixel positions (u = column, v = row, pixel centers at
 * integers), painted with a disc of `radius_px`. Its pixels are hard constraints.
 */
struct Stroke {
  StrokeLabel label = StrokeLabel::kForeground;
  double radius_px = 5.0;
  std::vector<Eigen::Vector2d> points_px;
};

/** Which cues the energy uses (paper 000, eqs. (4) and (8)). */
enum class SegmentationMode { kColor, kRange, kColorRange };

/** One request: the rectangle (outside = background), the strokes so far, the mode. */
struct SegmentationRequest {
  PixelRect rect;
  std::vector<Stroke> strokes;
  SegmentationMode mode = SegmentationMode::kColor;
};

/** Expected outcomes (bad input throws instead). */
enum class SegmentationStatus {
  kOk,
  /** The cancel token fired; the mask is the last complete one (possibly empty). */
  kCancelled,
  /** Nothing is known to be background (the rectangle is the whole image, no bg strokes). */
  kNoBackground,
  /** The cut labels no pixel foreground; the mask is all 0. */
  kEmpty,
};

/** Work done by one request. Times are wall-clock milliseconds. */
struct SegmentationStats {
  /** GrabCut iterations run (coarse + fine, or model iterations of a refinement). */
  int iterations = 0;
  /** E(alpha) of eq. (1) for the returned labels over the graph's free pixels. */
  double energy = 0.0;
  /** Value of the last max-flow (its augmentations, plus direct terminal flow). */
  double flow = 0.0;
  /** True when the request reused the previous graph, models and flow (a refinement). */
  bool refined = false;
  /** Graph size of the full-resolution cut, pixels. */
  int graph_width = 0;
  int graph_height = 0;
  double prepare_ms = 0.0;  ///< crops, strokes, coarse image, contrast (beta), n-links
  double model_ms = 0.0;    ///< component assignment, model learning, regional terms
  double flow_ms = 0.0;     ///< max-flow
  double total_ms = 0.0;
};

/** Result of one request. `mask` has the color image's size: 255 object, 0 elsewhere. */
struct SegmentationResult {
  SegmentationStatus status = SegmentationStatus::kOk;
  Image<uint8_t> mask;
  SegmentationStats stats;
};

}  // namespace tandem::perception

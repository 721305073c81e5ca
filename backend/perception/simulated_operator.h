#pragma once
/**
 * @file A simulated operator for interactive selection: the standard click simulator of the
 * interactive-segmentation benchmarks (a correction at the interior-most point of the larger
 * error region) and the whole selection protocol of paper 000's experiment (sec. VI-B): a
 * rectangle from the object's ground-truth box with a few pixels of jitter, then
 * foreground/background strokes at the largest error region until the mask's IoU reaches a
 * target or a stroke budget is spent.
 */

#include <cstdint>
#include <optional>
#include <vector>

#include "common/cancel.h"
#include "common/image.h"
#include "perception/graph_cut_segmenter.h"
#include "perception/segmentation_types.h"

namespace tandem::perception {

/** Ground-truth value of a pixel that counts as neither object nor background. */
inline constexpr uint8_t kTruthIgnore = 128;

/**
 * IoU of `mask` (non-zero = object) against `truth` (255 object, 0 background, kTruthIgnore
 * ignored), both of one size; 1 when both are empty. Throws std::invalid_argument when the
 * sizes differ.
 */
double MaskIoU(const Image<uint8_t>& mask, const Image<uint8_t>& truth);

/**
 * The tight box of truth's object pixels (255), or nullopt when there are none.
 */
std::optional<PixelRect> TruthBox(const Image<uint8_t>& truth);

/** One correction the simulated operator makes. */
struct Correction {
  StrokeLabel label = StrokeLabel::kForeground;  ///< fg for missed object, bg for extra mask
  int u = 0, v = 0;                              ///< pixel (column, row)
  /** Euclidean distance of (u, v) to the nearest pixel outside its error region, px (>= 1). */
  double depth_px = 0;
};

/**
 * The standard click simulator (as in the GrabCut/Berkeley NoC protocol): of the false-negative
 * (truth 255, mask 0) and false-positive (truth 0, mask set) regions, the pixel farthest from
 * any pixel outside its region (exact Euclidean distance transform; the image border counts
 * as outside), the false negative winning a tie, the first such pixel in row-major order.
 * Keeps its scratch buffers between calls (reuse one simulator per image size).
 * Not thread-safe.
 */
class ClickSimulator {
 public:
  /**
   * The next correction for `mask` against `truth` (same size, see MaskIoU), or nullopt
   * when no pixel is wrong. Throws std::invalid_argument when the sizes differ.
   */
  std::optional<Correction> Next(const Image<uint8_t>& mask, const Image<uint8_t>& truth);

 private:
  // Squared distances of the padded image, and the 1-D lower envelope's scratch.
  std::vector<int64_t> f_, d_;
  std::vector<int> v_;
  std::vector<double> z_;
};

/** How the simulated operator selects. Lengths in pixels. */
struct SimulatedOperatorParams {
  /** The rectangle: the truth box grown by this on every side... >= 0. */
  int box_margin_px = 4;
  /**
   * ...then each side moved by a uniform integer in [-box_jitter_px, box_jitter_px] (so with
   * jitter <= margin the rectangle still holds the whole box), clipped to the image. >= 0.
   */
  int box_jitter_px = 3;
  /**
   * Brush radius of a stroke, px; a stroke is a disc at the correction's pixel, its radius
   * cut to the error region's depth minus one so it does not paint over correct pixels. >= 0.
   */
  double stroke_radius_px = 6.0;
  /** Stop once the mask's IoU reaches this, (0, 1]. */
  double target_iou = 0.9;
  /** Most strokes after the rectangle, >= 0. */
  int max_strokes = 5;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/** What a simulated selection did and reached. */
struct SimulatedSelection {
  /** The last request (rectangle and every stroke made). */
  SegmentationRequest request;
  /** The last segmentation (its mask is the selection). */
  SegmentationResult result;
  /** IoU after the rectangle (index 0) and after each stroke. */
  std::vector<double> iou_trace;
  int strokes() const { return static_cast<int>(request.strokes.size()); }
  double iou() const { return iou_trace.empty() ? 0.0 : iou_trace.back(); }
  /** True when iou() >= target_iou. */
  bool reached = false;
  /** Wall time of all Segment() calls, ms. */
  double segment_ms = 0;
};

/**
 * Runs the protocol on `session` (its image) for the object `truth` marks (255; the
 * session's image size): rectangle, then ClickSimulator strokes until the IoU reaches
 * params.target_iou, params.max_strokes were made, no pixel is wrong, or a segmentation
 * returns a status other than ok/empty. `seed` draws the jitter (deterministic). Throws
 * std::invalid_argument for bad params, a size mismatch, or a truth without object pixels.
 * Polls `cancel` between requests (a cancelled run returns what it has).
 */
SimulatedSelection SimulateSelection(SegmentationSession& session, const Image<uint8_t>& truth,
                                     SegmentationMode mode, const SimulatedOperatorParams& params,
                                     uint64_t seed, const CancelToken& cancel = {});

}  // namespace tandem::perception

#pragma once
/**
 * @file The selection API's wire format: parsing and validating rectangles, strokes and modes
 * (errors name the field and the limit), and the JSON of a selection's answer. Shared by the
 * HTTP routes and `tandem segment`.
 */

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/selection_fit.h"
#include "app/selection_outline.h"
#include "common/service_error.h"
#include "perception/segmentation_types.h"

namespace tandem::app {

/** Sizes a selection accepts. */
struct SelectionLimits {
  int max_strokes = 200;  ///< strokes in one selection (after undo/redo)
  int max_points_per_stroke = 10000;
  double max_radius_px = 200;  ///< brush radius range [0, max]; 0 paints single pixels
};

/** Where the time of one selection answer went, wall-clock milliseconds. */
struct SelectionTiming {
  double queue_ms = 0;    ///< waiting for the worker (and for an older request to stop)
  double segment_ms = 0;  ///< SegmentationSession::Segment (stats split it further)
  double outline_ms = 0;  ///< contour tracing, area, bbox
  double fit_ms = 0;      ///< the FitHook, run after the answer (not part of total_ms)
  double total_ms = 0;    ///< from the service call to the answer being ready
};

/**
 * {queue, prepare, model, flow, segment, outline, fit, total}: prepare/model/flow from the
 * segmenter's stats, the rest from `timing`.
 */
nlohmann::json TimingJson(const SelectionTiming& timing,
                          const perception::SegmentationStats& stats);

/**
 * {"x", "y", "width", "height"} integers. Throws ServiceError kBadInput naming `field`
 * (or "<field>.x" ...) when missing or not an integer; bounds are checked by ValidateRect.
 */
perception::PixelRect ParseRect(const nlohmann::json& value, const std::string& field);
/** "color" | "range" | "color+range". Throws kBadInput naming `field`. */
perception::SegmentationMode ParseMode(const nlohmann::json& value, const std::string& field);
/**
 * {"label": "fg"|"bg", "radius_px": R, "points": [[x, y], ...]}; `prefix` is prepended to
 * field names ("strokes[3]." or ""). Throws kBadInput, or kTooLarge for too many points.
 */
perception::Stroke ParseStroke(const nlohmann::json& value, const std::string& prefix,
                               const SelectionLimits& limits);
/** A list of strokes (possibly empty). Throws kTooLarge past max_strokes, naming `field`. */
std::vector<perception::Stroke> ParseStrokes(const nlohmann::json& value, const std::string& field,
                                             const SelectionLimits& limits);

/** Throws kBadInput "rect" unless the rectangle has area and lies inside width x height. */
void ValidateRect(const perception::PixelRect& rect, int width, int height);
/**
 * Throws kBadInput naming "<prefix>points" unless every point lies in [0, width - 1] x
 * [0, height - 1] (pixel centers at integers).
 */
void ValidateStroke(const perception::Stroke& stroke, const std::string& prefix, int width,
                    int height);

const char* ModeName(perception::SegmentationMode mode);
const char* StatusName(perception::SegmentationStatus status);
nlohmann::json RectJson(const perception::PixelRect& rect);
nlohmann::json StrokesJson(const std::vector<perception::Stroke>& strokes);
/** [{"hole": bool, "points": [[i, j], ...]}, ...] in pixel-edge coordinates. */
nlohmann::json OutlineJson(const Outline& outline);
/** {"xyz": [..], "quat_wxyz": [..]}. */
nlohmann::json WirePoseJson(const Eigen::Isometry3d& X);
/**
 * null; {"status": "pending"} while the fit runs; or {status, model, X_WO, fitness, grasps:
 * [{X_WG, approach, width_m, score}], fit_ms, message (when not empty)}.
 */
nlohmann::json FitJson(const std::optional<SelectionFit>& fit);

}  // namespace tandem::app

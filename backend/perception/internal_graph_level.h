#pragma once
/**
 * @file The segmenter's state at one resolution: the graph's pixels (the unknown region plus
 * a one-pixel ring of known background), their labels, hard constraints, regional and
 * boundary weights, the models, and the max-flow graph kept for refinement.
 */

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/image.h"
#include "perception/color_model.h"
#include "perception/internal_grid_max_flow.h"
#include "perception/range_model.h"
#include "perception/segmentation_params.h"
#include "perception/segmentation_types.h"

namespace tandem::perception::internal {

enum HardLabel : uint8_t { kSoft = 0, kHardFg = 1, kHardBg = 2 };

/** Foreground and background models of eqs. (2) and (3). */
struct Models {
  ColorGmm fg_color, bg_color;
  RangeHistogram fg_range, bg_range;
};

/** One resolution of the graph. Level pixel (x, y) covers full-resolution pixels
 * [x0 + x * scale, x0 + (x + 1) * scale) in u, likewise in v. */
struct GraphLevel {
  int width = 0, height = 0;
  int x0 = 0, y0 = 0;
  int scale = 1;
  SegmentationMode mode = SegmentationMode::kColor;
  bool use_range = false;                 // mode needs depth and depth is present
  std::vector<float> rgb;                 // 3 per pixel, 8-bit units (block means)
  std::vector<float> depth_m;             // per pixel, 0 = none; empty when !use_range
  std::vector<uint8_t> hard;              // HardLabel
  std::vector<uint8_t> fg;                // current label, 1 = foreground
  std::vector<float> cost_fg, cost_bg;    // regional term R of eq. (4) per label
  std::vector<uint8_t> comp_fg, comp_bg;  // component assignment k_i per label
  std::vector<float> nlink;         // 4 per pixel: weights to directions 4..7 (eq. (8) * gamma)
  std::vector<float> edge_scratch;  // BuildBoundaryTerms' per-pair depth differences
  // Background pixels outside the graph, sampled; sample j stands for outside_weight[j]
  // level pixels (times far_background_weight beyond the band).
  std::vector<float> outside_rgb, outside_depth_m, outside_weight;
  // Depth cues (range modes; empty otherwise): reliability of each depth in [0, 1], and the
  // support prior's extra cost of labelling the pixel object / background.
  std::vector<float> depth_weight, support_fg, support_bg;
  // Geodesic reach of the strokes (ComputeSeedBias; empty = none): the extra cost of labelling
  // the pixel object / background.
  std::vector<float> seed_fg, seed_bg;
  float hard_cap = 0.0f;  // terminal capacity of a hard constraint
  GridMaxFlow graph;
  size_t size() const { return static_cast<size_t>(width) * height; }
};

/** Where the graph goes in the full-resolution image. */
struct GraphRegion {
  PixelRect unknown;  // rectangle plus foreground strokes: the free pixels
  PixelRect graph;    // unknown grown by the ring, clipped to the image
};

// --- internal_graph_level.cc ---
/** The unknown region (rect and fg-stroke discs) and the graph rectangle with a ring of
 * `ring_px` pixels. */
GraphRegion ComputeRegion(const ImageRgb8& color, const SegmentationRequest& request, int ring_px);
/** Fills level's pixels (block means of `scale` x `scale`), initial labels (inside the
 * unknown region = foreground) and hard constraints from the ring and the strokes. */
void BuildLevel(const ImageRgb8& color, const DepthImage& depth, const GraphRegion& region,
                const SegmentationRequest& request, int scale, GraphLevel* level);
/** Writes level.hard from the ring and the strokes; returns the pixels whose value changed. */
std::vector<int> RasterizeHard(const GraphRegion& region, const std::vector<Stroke>& strokes,
                               GraphLevel* level);
/**
 * When `now` is `before` with strokes appended (the usual next click), paints only those into
 * level.hard and returns the pixels whose value changed; otherwise (a stroke removed or
 * changed) nothing, and the caller rasterises all of them again.
 */
std::optional<std::vector<int>> PaintAddedStrokes(const std::vector<Stroke>& before,
                                                  const std::vector<Stroke>& now,
                                                  GraphLevel* level);
/** Samples background pixels outside `graph` (about params.max_background_samples) into
 * level: those within the band (params.background_band) around `graph` weigh the pixels they stand
 * for, those beyond it that times params.far_background_weight. */
void SampleOutside(const ImageRgb8& color, const DepthImage& depth, const PixelRect& graph,
                   const SegmentationParams& params, GraphLevel* level);

// --- internal_depth_cues.cc ---
/** Axial depth noise of a structured-light sensor at depth z, meters (Nguyen et al. 2012). */
double DepthSigma(double z_m);
/**
 * The support under a rectangle, as a plane in inverse depth: 1 / z = a u + b v + c (a plane in
 * the camera frame is linear in (u, v) there, so no intrinsics are needed).
 */
struct SupportPlane {
  bool valid = false;
  double a = 0.0, b = 0.0, c = 0.0;
  /** Depth of the plane along pixel (u, v)'s ray; <= 0 where the ray misses it. */
  double DepthAt(double u, double v) const {
    const double w = a * u + b * v + c;
    return w > 1e-6 ? 1.0 / w : 0.0;
  }
};
/**
 * RANSAC (fixed seed) over the valid depths of `rect` grown by half its size: the plane with
 * most inliers less the points behind it (a support has little below it; an object's face has
 * the table behind it), refined by least squares. Invalid if under 15 % of the points fit.
 */
SupportPlane FitSupportPlane(const DepthImage& depth, const PixelRect& rect);
/**
 * Surfaces above the support that reach outside the rectangle (more than
 * params.crossing_outside_fraction of their pixels inside; the rectangle encloses the object,
 * so such a surface is another object, e.g. one in front of the target): 8-connected
 * components of "above" pixels, neighbours joined where depth changes by less than the noise
 * allows, concave creases (params.crease_sigmas) joining nothing, over the rectangle grown by
 * its size on every side (subsampled to ~300k pixels). Without the crease split the surface
 * with most pixels inside is never crossing.
 */
struct CrossingMap {
  PixelRect window;  // x, y: first full-resolution pixel; width, height: samples
  int stride = 1;
  std::vector<uint8_t> crossing;  // per sample; empty = none known
  bool At(double u, double v) const {
    if (crossing.empty()) return false;
    const int x = static_cast<int>(std::lround((u - window.x) / stride));
    const int y = static_cast<int>(std::lround((v - window.y) / stride));
    if (x < 0 || y < 0 || x >= window.width || y >= window.height) return false;
    return crossing[static_cast<size_t>(y) * window.width + x] != 0;
  }
};
CrossingMap FindCrossingSurfaces(const DepthImage& depth, const SupportPlane& plane,
                                 const PixelRect& rect, const SegmentationParams& params);
/**
 * GrabCut's first labels less the support: soft foreground pixels that cost more as object
 * than as background by the support prior (on or behind the plane) start as background, unless
 * that leaves under 5 % of them (a flat object keeps GrabCut's start). Needs ComputeDepthCues.
 */
void StartWithoutSupport(GraphLevel* level);
/** Fills level.depth_weight, support_fg, support_bg from level.depth_m (use_range only). */
void ComputeDepthCues(const SupportPlane& plane, const CrossingMap& crossing,
                      const SegmentationParams& params, GraphLevel* level);

// --- internal_seeds.cc ---
/**
 * The geodesic reach of strokes[first..]: from each stroke's pixels, a Dijkstra over the
 * level's 8-grid of soft pixels with step cost length + params.seed_color_cost * |color
 * difference|, bounded by params.seed_radius_px; a pixel at distance d costs
 * params.seed_weight * (1 - d / radius) more to label against the stroke, the largest over
 * strokes kept in level.seed_fg / seed_bg (allocated on first use) and, once the regional
 * terms exist, added to cost_fg / cost_bg as well. Pixels whose bias rose are appended to
 * `raised` (may be null). Nothing when seed_radius_px is 0.
 */
void AddSeedBias(const std::vector<Stroke>& strokes, size_t first, const SegmentationParams& params,
                 GraphLevel* level, std::vector<int>* raised);
/** Removes all strokes' reach, from the regional terms too; the pixels it covered are appended
 * to `changed` (may be null). */
void ClearSeedBias(GraphLevel* level, std::vector<int>* changed);

// --- internal_energy.cc ---
/** Sets level.nlink and the max-flow graph's n-links (eqs. (5)-(8), 8-neighbourhood).
 * `depth_led` (color + range): a pair whose depths are reliable (level.depth_weight) takes
 * eq. (7)'s depth term alone, eq. (8) only in proportion to the smaller unreliability (see
 * SegmentationParams::depth_led_boundary). */
void BuildBoundaryTerms(double smoothness, bool depth_led, GraphLevel* level);
/** Regional terms (eqs. (2)-(4)) and component assignments of every pixel under `models`;
 * params.color_mixture_cost: the color term over the whole mixture instead of the assigned
 * component; params.range_sum: color + range summed instead of eq. (4)'s L2 norm. */
void ComputeRegional(const Models& models, const SegmentationParams& params, GraphLevel* level);
/** Terminal capacities of pixel i from its regional terms or hard constraint. */
void SetTerminal(int i, GraphLevel* level);
/** SetTerminal() of every pixel. */
void SetTerminals(GraphLevel* level);
/** E(alpha) of eq. (1) over the graph's free pixels and all its pairs. */
double Energy(const GraphLevel& level);

// --- internal_model_fit.cc ---
/** Depth limits of the whole depth image (valid pixels), for the histograms' range. */
struct DepthRange {
  double min_m = 0.0, max_m = 0.0;
  bool any = false;
};
DepthRange FindDepthRange(const DepthImage& depth);
/** Initial models from the current labels: Orchard-Bouman clusters, then one fit. */
void InitModels(const SegmentationParams& params, const DepthRange& range, GraphLevel* level,
                Models* models);
/** Refits models to the current labels and component assignments (GrabCut's learn step).
 * Returns false if a label has no pixels (its color model would be empty). */
bool LearnModels(const SegmentationParams& params, const DepthRange& range, const GraphLevel& level,
                 Models* models);

}  // namespace tandem::perception::internal

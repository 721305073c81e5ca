#pragma once
/** @file Tuning parameters of the graph-cut segmenter (paper 000, section V, eqs. (1)-(8)). */

#include <vector>

namespace tandem::perception {

/**
 * Parameters of GraphCutSegmenter / SegmentationSession. Defaults were chosen on the GrabCut
 * benchmark (tests/bench/segmentation_bench.cc; numbers in backend/perception/README.md).
 */
struct SegmentationParams {
  /** Gaussians per color model (foreground and background each), K in eq. (2). >= 1. */
  int gmm_components = 5;
  /**
   * Most GrabCut iterations (assign components, learn models, cut) for a new rectangle.
   * Stops earlier once fewer than `convergence_fraction` of the graph's pixels change label.
   * >= 1.
   */
  int iterations = 8;
  /** Early stop: fraction of graph pixels that changed label in the last cut, [0, 1]. */
  double convergence_fraction = 0.001;
  /** gamma of eq. (1): weight of the boundary term against the regional term. > 0. */
  double smoothness = 50.0;
  /**
   * gamma of eq. (1) in the range and color+range modes (with depth). Lower than `smoothness`:
   * depth histograms separate an object from the table at its distance by only a few nats,
   * and eq. (8) keeps n-links strong wherever depth is smooth. > 0.
   */
  double range_smoothness = 15.0;
  /**
   * Added to the diagonal of every color covariance, in (8-bit units)^2. At >= 1/(2 pi) it
   * keeps -log p of eq. (2) non-negative, which the L2 combination of eq. (4) needs. > 0.
   */
  double color_variance_floor = 1.0;
  /**
   * Color regional term: false = eq. (2), the pixel's assigned component only; true = the whole
   * mixture, -log sum_k pi_k N(c | k) (as cv::grabCut). The assignment k_i is the same.
   */
  bool color_mixture_cost = false;
  /** Bin width of the depth histograms of eq. (3), meters. > 0. */
  double range_bin_m = 0.01;
  /** Pseudo-count added to every depth-histogram bin (Laplace smoothing), so -log is finite. */
  double range_prior_count = 1.0;
  /**
   * The iterations of a new rectangle run on the image block-averaged down to about this many
   * graph pixels; one full-resolution iteration and the exact cut follow. 0 = all iterations at
   * full resolution.
   */
  int coarse_target_px = 40000;
  /**
   * Most pixels of the final graph: a larger rectangle is cut on block means of the smallest
   * block size that fits (2x2 for a 2448x2050 frame), and the mask filled block-wise (its
   * boundary then has that block's precision). 0 = always full resolution. >= 0.
   */
  int fine_max_px = 1 << 20;
  /** GrabCut iterations at the final resolution after the coarse ones (>= 1). */
  int fine_iterations = 1;
  /**
   * After strokes change: model iterations (re-learn models from the new labels, cut again) on
   * top of the cut with the new hard constraints. 0 = keep the models, only re-cut.
   */
  int refine_model_iterations = 1;
  /**
   * A refinement answers after its cut with the new strokes and leaves its model iterations
   * (refine_model_iterations) to SegmentationSession::Polish(), which a caller runs after
   * showing that answer (the page's server does, on its worker); a later Segment() runs a
   * pending Polish first, so the sequence of masks does not depend on whether it was called.
   * false = Segment() runs them before answering.
   */
  bool defer_refine_model_iterations = false;
  /**
   * A first mask with a coarse level answers from it (blocks of the coarse scale, upsampled)
   * and leaves the full-resolution level (`fine_iterations`) for SegmentationSession::Polish();
   * a later Segment() runs it first, so the masks of refinements never depend on whether the
   * caller polished. false = Segment() answers at full resolution.
   */
  bool defer_fine_level = false;
  /** Most background pixels outside the graph sampled for the background models. >= 100. */
  int max_background_samples = 40000;
  /**
   * Width of the "near" background band around the graph, as a fraction of the rectangle's
   * mean side ((width + height) / 2): background samples within it weigh the pixels they
   * stand for, those beyond it `far_background_weight` times that. 0 = no band (every
   * outside pixel weighs the same, as cv::grabCut). >= 0.
   */
  double background_band = 0.1;
  /** Weight of an outside sample beyond the band relative to one inside it, [0, 1]. */
  double far_background_weight = 0.1;

  /**
   * A rectangle over the whole image with no background stroke: the band of this fraction of
   * the image's shorter side along its border is taken as background (the object rarely
   * reaches the frame's edge; GrabCut and cv::grabCut have no background to learn from). 0 =
   * refuse such a request (status kNoBackground). [0, 0.5).
   */
  double frame_border_fraction = 0.02;
  /**
   * A new rectangle whose mask comes back empty is segmented again with gamma times each of
   * these in turn until one is not (GrabCut's shrinking bias: on a small object the boundary
   * term outweighs the regional one). Empty = no retry. Each in (0, 1).
   */
  std::vector<double> empty_retry_boundary_scales = {0.5, 0.25};

  // --- Strokes with geodesic reach (issue 13, item 2) ---
  /**
   * A stroke also argues for the pixels a path of similar color joins to it: within this
   * geodesic radius (full-resolution px; step length + seed_color_cost * color difference)
   * labelling against the stroke costs up to seed_weight nats, falling linearly to 0 at the
   * radius. 0 = strokes reach only their brush (the paper). 160 / 16 / 0.5 were chosen on the
   * GrabCut set's tuning half (README.md). >= 0.
   */
  double seed_radius_px = 160.0;
  /** Nats at the stroke itself (see seed_radius_px). >= 0. */
  double seed_weight = 16.0;
  /** Geodesic length added per 8-bit unit of color difference between neighbours (color and
   * color + range modes). >= 0. */
  double seed_color_cost = 0.5;
  /**
   * Range modes: geodesic length added per meter of depth difference between neighbours (a
   * neighbour without depth ends the path); range mode uses depth alone, color + range both.
   * >= 0.
   */
  double seed_depth_cost = 3000.0;

  // --- Depth on real sensors (issue 13; deviations from eqs. (3), (4), (8), README.md) ---
  /**
   * Weight each pixel's range terms by how far its depth can be trusted: 0 without depth,
   * lower where it differs from its 3x3 neighbourhood's median by more than the sensor's noise
   * at that distance (mixed pixels at depth edges). false = every valid depth counts fully.
   */
  bool depth_reliability = true;
  /**
   * The support plane prior (range modes): the plane under the rectangle (RANSAC on inverse
   * depth around it) is background evidence. A pixel on or behind it costs this many nats
   * (times its reliability) to label object; 0 = no plane prior. >= 0.
   */
  double support_weight = 4.0;
  /**
   * Color + range regional term: false = eq. (4), the L2 norm of the two costs; true = their sum
   * with the range cost times `range_weight` (independent cues: the product of likelihoods).
   * Eq. (4)'s norm hides the smaller term: sqrt(20^2 + 3^2) is 20.2, so a few nats of depth
   * evidence hardly move a pixel whose color costs 20.
   */
  bool range_sum = true;
  /** Weight of the range cost in the sum (range_sum). >= 0. */
  double range_weight = 1.0;
  /**
   * Weight of the color cost in the sum (range_sum): a GMM fitted to the pixels it scores is
   * overconfident, so its nats count for less than the depth's. >= 0.
   */
  double color_weight = 1.0;
  /**
   * Color + range: the first GrabCut iterations (the coarse level, or the only level of a small
   * rectangle) run in range mode, and color joins from the labels they leave. GrabCut's color
   * models start from the whole rectangle, so an occluder or a table patch inside it seeds the
   * object's GMM; depth, with the support and crossing priors, starts much closer (README.md).
   * false = color + range from the start (eq. (4) throughout).
   */
  bool color_range_starts_with_range = true;
  /**
   * Color + range boundary term: a neighbour pair whose two depths are reliable (reliability r,
   * the smaller of the two, see depth_reliability) takes eq. (7)'s depth term alone, and eq.
   * (8)'s combination with the color term only in proportion to 1 - r. Eq. (8) is never weaker
   * than its color term, so print, texture and highlights inside an object whose depth is
   * smooth still offer the cut a path; depth edges are where objects end, and color takes
   * over where depth is missing or mixed. On mOSD (box + 8 px) c+r IoU 0.875 -> 0.879 and
   * NoC@90 1.49 -> 1.38; on the 7 PCL frames 0.894 -> 0.891, on the rendered scenes
   * 0.975 -> 0.970 (README.md), and the rendered coffee cup of paper 000's experiment test
   * (IoU 0.936 -> 0.925) is then placed toppled. Off by default: it does not improve every
   * set. false = eq. (8) everywhere.
   */
  bool depth_led_boundary = false;
  /** A pixel clearly above the support costs this many nats to label background. >= 0. */
  double above_support_weight = 1.0;
  /**
   * Objects crossing the rectangle (range modes, with a support plane): the rectangle encloses
   * the object, so a surface above the support that continues smoothly in depth (no jump of
   * more than the sensor's noise) into the known background outside the rectangle is another
   * object, e.g. one in front of the target. Its pixels cost this many nats (times their
   * reliability) to label object. 0 = off. >= 0.
   */
  double crossing_weight = 6.0;
  /**
   * Crossing surfaces are split at concave creases (where one object stands on, leans on or is
   * seen against another without a depth jump: a box lying on a book, a small box on a
   * bigger one): a pixel whose inverse depth has a second difference (baseline ~4 px, any of 4
   * directions) above this many sigmas of the sensor's noise joins no surface. In inverse depth
   * a plane is affine in (u, v), and a concave 3D edge is a valley, so no intrinsics are needed.
   * 0 = no split. >= 0.
   */
  double crease_sigmas = 3.0;
  /**
   * A surface is crossing when its pixels outside the rectangle are more than this fraction of
   * those inside (the operator's rectangle encloses the target). (0, 100].
   */
  double crossing_outside_fraction = 0.1;
};

}  // namespace tandem::perception

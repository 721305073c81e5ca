#pragma once
/** @file The outline of a binary mask: closed polygons along its pixel edges. */

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "common/image.h"

namespace tandem::app {

/**
 * One closed polygon of an outline, in pixel-edge coordinates: vertex (i, j) is the corner
 * shared by pixels (i - 1, j - 1) and (i, j), so pixel (u, v) spans [u, u + 1] x [v, v + 1]
 * (canvas coordinates). Consecutive collinear vertices are merged; the last vertex connects
 * back to the first. Filling all rings of an outline with the even-odd rule reproduces the
 * mask exactly.
 */
struct OutlineRing {
  std::vector<Eigen::Vector2i> points;
  /** True for the boundary of a hole (background enclosed by the object). */
  bool hole = false;
};

/** Limits of TraceOutline. */
struct OutlineParams {
  /** Nonzero mask values are the object. */
  uint8_t threshold = 1;
  /** Stop adding rings once this many vertices are out (pathological, noisy masks). >= 4. */
  size_t max_vertices = 200000;
};

/** An outline and whether TraceOutline stopped at OutlineParams::max_vertices. */
struct Outline {
  std::vector<OutlineRing> rings;
  bool truncated = false;
};

/**
 * Traces the boundaries between object pixels (value >= threshold) and the rest of a
 * 1-channel mask, image border included. Object pixels that touch only diagonally belong to
 * one ring (8-connectivity, as the segmenter's 8-neighbourhood); background is 4-connected.
 * Outer rings run clockwise on screen (positive shoelace area with y down), holes
 * counter-clockwise. Throws std::invalid_argument for a mask that is not 1-channel.
 */
Outline TraceOutline(const Image<uint8_t>& mask, const OutlineParams& params = {});

/** Signed area of a ring (shoelace, y down): positive for outer rings, negative for holes. */
double SignedArea(const OutlineRing& ring);

}  // namespace tandem::app

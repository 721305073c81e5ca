#pragma once
// Scoring a mask against a 0/1 truth vector (row-major, the image's size) and the rectangle a
// benchmark draws around it: shared by selection_cues_bench and the figures tests that check
// its numbers.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/image.h"
#include "perception/segmentation_types.h"

namespace tandem::testing {

/** Intersection over union of mask != 0 and truth != 0 (1 when both are empty). */
inline double TruthIou(const Image<uint8_t>& mask, const std::vector<uint8_t>& truth) {
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const bool p = mask.vector()[i] != 0, t = truth[i] != 0;
    inter += p && t;
    uni += p || t;
  }
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 1.0;
}

/** The truth's bounding box grown by `margin` pixels, clipped to the w x h image. */
inline perception::PixelRect TruthBoxPlus(const std::vector<uint8_t>& truth, int w, int h,
                                          int margin) {
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (!truth[static_cast<size_t>(v) * w + u]) continue;
      x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
    }
  }
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(w - 1, x1 + margin), y1 = std::min(h - 1, y1 + margin);
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace tandem::testing

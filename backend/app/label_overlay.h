#pragma once
/** @file Label images drawn over the frame in gray, for the commands' preview images. */

#include <cstdint>
#include <functional>

#include "common/image.h"

namespace tandem::app {

/** How one label is drawn: its color and opacity (alpha 0 = not drawn). */
struct LabelTint {
  uint8_t rgb[3] = {0, 0, 0};
  double alpha = 0;
};

/**
 * `color` in gray (mid-gray where it has another size) with each pixel of label id > 0 mixed
 * with tint(id). `labels` sets the size.
 */
ImageRgb8 TintLabelsOverGray(const ImageRgb8& color, const LabelImage& labels,
                             const std::function<LabelTint(int id)>& tint);

}  // namespace tandem::app

#pragma once
/** @file Input checks of the segmenter: each throws std::invalid_argument naming the field. */

#include "common/image.h"
#include "perception/segmentation_types.h"

namespace tandem::perception::internal {

/** Color 3-channel and non-empty; depth empty or 1-channel of the same size. */
void ValidateImages(const ImageRgb8& color, const DepthImage& depth_m);
/** Rectangle inside the image with positive area; stroke points inside, radii in [0, 10^4];
 * a range mode only with depth. */
void ValidateRequest(const SegmentationRequest& request, int width, int height, bool has_depth);

}  // namespace tandem::perception::internal

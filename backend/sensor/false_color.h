#pragma once
/** @file False-colour views of depth and label images, for people (never for processing). */

#include <utility>

#include "common/image.h"

namespace tandem::sensor {

/**
 * Maps depth in meters to a turbo-like rainbow: min_m -> dark blue, through cyan, green and
 * yellow, to dark red at max_m (values outside are clamped); missing readings (0 or NaN) are
 * black. Throws std::invalid_argument unless 0 <= min_m < max_m.
 */
ImageRgb8 FalseColorDepth(const DepthImage& depth_m, double min_m, double max_m);

/**
 * The (min, max) of the valid (> 0, finite) readings, for FalseColorDepth's range; (0, 1)
 * for an image without any, and max = min + 1 when all readings are equal.
 */
std::pair<double, double> ValidDepthRange(const DepthImage& depth_m);

/**
 * Colours each label id with a distinct, saturated colour (stable for an id: neighbouring ids
 * get far-apart hues); label 0 ("no object") is black.
 */
ImageRgb8 LabelColors(const LabelImage& labels);

/** The colour LabelColors gives `label`, as {r, g, b}. */
void LabelColor(uint16_t label, uint8_t rgb[3]);

}  // namespace tandem::sensor

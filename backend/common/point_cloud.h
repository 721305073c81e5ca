#pragma once
/** @file An organized point cloud as a plain value (PCL conversion lives in sensor/). */

#include <cstdint>
#include <limits>
#include <vector>

namespace tandem {

/** A point with color; x, y, z in meters in the cloud's frame, NaN for "no reading". */
struct PointXyzRgb {
  float x = std::numeric_limits<float>::quiet_NaN();
  float y = std::numeric_limits<float>::quiet_NaN();
  float z = std::numeric_limits<float>::quiet_NaN();
  uint8_t r = 0, g = 0, b = 0;
  bool valid() const { return z == z; }  // NaN compares unequal
};

/**
 * Organized cloud: one point per pixel, row-major, width x height (height 1 = unorganized).
 * Points are in the camera's optical frame C unless a producer says otherwise.
 */
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  std::vector<PointXyzRgb> points;

  const PointXyzRgb& at(int u, int v) const { return points[static_cast<size_t>(v) * width + u]; }
  PointXyzRgb& at(int u, int v) { return points[static_cast<size_t>(v) * width + u]; }
  size_t CountValid() const {
    size_t n = 0;
    for (const auto& p : points) n += p.valid() ? 1 : 0;
    return n;
  }
};

}  // namespace tandem

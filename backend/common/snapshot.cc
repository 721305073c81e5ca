#include "common/snapshot.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem {
namespace {

void CheckSize(const char* what, int width, int height, int channels, int want_channels,
               const CameraIntrinsics& intrinsics) {
  if (width != intrinsics.width || height != intrinsics.height || channels != want_channels) {
    throw std::invalid_argument(
        std::string("BuildOrganizedCloud: ") + what + " is " + std::to_string(width) + "x" +
        std::to_string(height) + "x" + std::to_string(channels) + ", intrinsics want " +
        std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height) + "x" +
        std::to_string(want_channels));
  }
}

}  // namespace

void BuildOrganizedCloud(const ImageRgb8& color, const DepthImage& depth_m,
                         const CameraIntrinsics& intrinsics, OrganizedCloud& cloud) {
  intrinsics.Validate();
  CheckSize("color", color.width(), color.height(), color.channels(), 3, intrinsics);
  CheckSize("depth_m", depth_m.width(), depth_m.height(), depth_m.channels(), 1, intrinsics);
  const int w = intrinsics.width, h = intrinsics.height;
  cloud.width = w;
  cloud.height = h;
  cloud.points.resize(static_cast<size_t>(w) * h);
  // Per-column and per-row factors so the inner loop is two multiplies.
  const float inv_fx = static_cast<float>(1.0 / intrinsics.fx_px);
  const float inv_fy = static_cast<float>(1.0 / intrinsics.fy_px);
  const float nan = std::nanf("");
  const uint8_t* rgb = color.data();
  const float* z = depth_m.data();
  for (int v = 0; v < h; ++v) {
    const float yf = (static_cast<float>(v) - static_cast<float>(intrinsics.cy_px)) * inv_fy;
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      PointXyzRgb& p = cloud.points[i];
      p.r = rgb[3 * i];
      p.g = rgb[3 * i + 1];
      p.b = rgb[3 * i + 2];
      const float zi = z[i];
      if (zi > 0.0f && std::isfinite(zi)) {
        const float xf = (static_cast<float>(u) - static_cast<float>(intrinsics.cx_px)) * inv_fx;
        p.x = xf * zi;
        p.y = yf * zi;
        p.z = zi;
      } else {
        p.x = p.y = p.z = nan;
      }
    }
  }
}

}  // namespace tandem

#include "app/label_overlay.h"

namespace tandem::app {

ImageRgb8 TintLabelsOverGray(const ImageRgb8& color, const LabelImage& labels,
                             const std::function<LabelTint(int id)>& tint) {
  const int w = labels.width(), h = labels.height();
  ImageRgb8 out(w, h, 3);
  const bool has_color = color.width() == w && color.height() == h && color.channels() == 3;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double gray = has_color ? 0.299 * color.at(u, v, 0) + 0.587 * color.at(u, v, 1) +
                                          0.114 * color.at(u, v, 2)
                                    : 128.0;
      const int id = labels.at(u, v);
      const LabelTint t = id > 0 ? tint(id) : LabelTint{};
      for (int c = 0; c < 3; ++c) {
        out.at(u, v, c) = static_cast<uint8_t>((1 - t.alpha) * gray + t.alpha * t.rgb[c]);
      }
    }
  }
  return out;
}

}  // namespace tandem::app

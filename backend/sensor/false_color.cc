#include "sensor/false_color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::sensor {
namespace {

using Rgb = std::array<uint8_t, 3>;

// Key colours of a turbo-like map (perceptually ordered, dark at both ends), evenly spaced.
constexpr std::array<Rgb, 9> kKeys = {{{48, 18, 59},
                                       {67, 105, 228},
                                       {40, 170, 240},
                                       {28, 226, 182},
                                       {110, 254, 90},
                                       {206, 235, 53},
                                       {253, 170, 40},
                                       {229, 78, 10},
                                       {122, 4, 3}}};

std::array<Rgb, 256> MakeLut() {
  std::array<Rgb, 256> lut{};
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0 * (kKeys.size() - 1);
    const int k = std::min(static_cast<int>(t), static_cast<int>(kKeys.size()) - 2);
    const double a = t - k;
    for (int c = 0; c < 3; ++c) {
      lut[i][c] = static_cast<uint8_t>(std::lround((1 - a) * kKeys[k][c] + a * kKeys[k + 1][c]));
    }
  }
  return lut;
}

// HSV (s = v = 1 scaled) to RGB, h in [0, 1).
Rgb Hue(double h, double s, double v) {
  const double h6 = h * 6.0;
  const int sector = static_cast<int>(h6) % 6;
  const double f = h6 - std::floor(h6);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    case 5:
      r = v, g = p, b = q;
      break;
    default:
      break;
  }
  auto to8 = [](double x) { return static_cast<uint8_t>(std::lround(255.0 * x)); };
  return {to8(r), to8(g), to8(b)};
}

}  // namespace

std::pair<double, double> ValidDepthRange(const DepthImage& depth_m) {
  float mn = INFINITY, mx = 0;
  const float* z = depth_m.data();
  for (size_t i = 0; i < depth_m.size(); ++i) {
    if (z[i] > 0 && std::isfinite(z[i])) {
      mn = std::min(mn, z[i]);
      mx = std::max(mx, z[i]);
    }
  }
  const double lo = std::isfinite(mn) ? mn : 0.0;
  return {lo, mx > lo ? mx : lo + 1.0};
}

ImageRgb8 FalseColorDepth(const DepthImage& depth_m, double min_m, double max_m) {
  if (!(min_m >= 0 && max_m > min_m)) {
    throw std::invalid_argument("FalseColorDepth: need 0 <= min_m < max_m, got min_m = " +
                                std::to_string(min_m) + ", max_m = " + std::to_string(max_m));
  }
  static const std::array<Rgb, 256> kLut = MakeLut();  // constant table, built once
  ImageRgb8 out(depth_m.width(), depth_m.height(), 3);
  const float scale = static_cast<float>(256.0 / (max_m - min_m));
  const float* z = depth_m.data();
  uint8_t* rgb = out.data();
  for (size_t i = 0; i < depth_m.size(); ++i) {
    if (!(z[i] > 0.0f) || !std::isfinite(z[i])) {
      continue;  // stays black
    }
    // 256 equal bins over [min_m, max_m]: truncation picks the bin.
    const float t = std::clamp((z[i] - static_cast<float>(min_m)) * scale, 0.0f, 255.0f);
    const Rgb& c = kLut[static_cast<int>(t)];
    rgb[3 * i] = c[0];
    rgb[3 * i + 1] = c[1];
    rgb[3 * i + 2] = c[2];
  }
  return out;
}

void LabelColor(uint16_t label, uint8_t rgb[3]) {
  if (label == 0) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  // Golden-ratio hue steps keep consecutive ids far apart; value/saturation vary slowly so
  // ids that wrap around the hue circle still differ.
  const double h = std::fmod(label * 0.6180339887498949, 1.0);
  const double s = 0.55 + 0.45 * ((label / 7) % 2);
  const double v = 0.75 + 0.25 * ((label / 3) % 2);
  const Rgb c = Hue(h, s, v);
  rgb[0] = c[0];
  rgb[1] = c[1];
  rgb[2] = c[2];
}

ImageRgb8 LabelColors(const LabelImage& labels) {
  ImageRgb8 out(labels.width(), labels.height(), 3);
  const uint16_t* l = labels.data();
  uint8_t* rgb = out.data();
  uint16_t last = 0;
  uint8_t last_rgb[3] = {0, 0, 0};
  for (size_t i = 0; i < labels.size(); ++i) {
    if (l[i] != last) {  // labels come in runs; recolour only on change
      last = l[i];
      LabelColor(last, last_rgb);
    }
    rgb[3 * i] = last_rgb[0];
    rgb[3 * i + 1] = last_rgb[1];
    rgb[3 * i + 2] = last_rgb[2];
  }
  return out;
}

}  // namespace tandem::sensor

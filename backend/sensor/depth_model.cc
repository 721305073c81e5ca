// GCC 12's -O2 vectorises only loops without a remainder; the row loops here need the
// "cheap" cost model (measured at 640x480: 5.5 -> 4.6 ms per ApplyDepthModel). A pragma
// rather than a CMake flag, so clang-based tools reading compile_commands.json still parse
// it; before every include, so that inlining across the headers is not blocked by differing
// optimisation attributes (measured: placed after them, it doubles the time).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("vect-cost-model=cheap")
#endif

#include "sensor/depth_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tandem::sensor {
namespace {

constexpr uint16_t kKeepAll = 65535;

[[noreturn]] void ThrowField(const char* field, double value, const char* limit) {
  std::ostringstream os;
  os << "DepthNoiseParams." << field << " = " << value << " is out of range (" << limit << ")";
  throw std::invalid_argument(os.str());
}

// splitmix64's finaliser over (seed, pixel, stream): a counter-based RNG, so every pixel's
// draw is independent of evaluation order and costs no state.
uint64_t Hash(uint64_t seed, uint64_t index, uint64_t stream) {
  uint64_t x = seed ^ (index * 0x9E3779B97F4A7C15ull) ^ (stream * 0xD1B54A32D192ED03ull);
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

// Standard normal draws by inverse-CDF table lookup (16 KB, stays in L1): 3-4x cheaper than
// Box-Muller's log/sqrt/cos per pixel. Linear interpolation between the 4096 quantiles; the
// tails are cut at +-3.49 sigma (probability 4.8e-4), which changes the variance by < 0.2%.
class NormalTable {
 public:
  static constexpr int kSize = 4096;
  NormalTable() {
    // Newton on Phi(x) = p from the previous quantile (Phi is convex for x < 0, so each
    // solve converges from the right after one step); the upper half mirrors the lower.
    double x = -4.0;
    for (int k = 0; k < kSize / 2; ++k) {
      const double p = (k + 0.5) / kSize;
      for (int it = 0; it < 30; ++it) {
        const double f = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
        const double dx = f / (std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi));
        x -= dx;
        if (std::abs(dx) < 1e-12) {
          break;
        }
      }
      q_[k] = static_cast<float>(x);
      q_[kSize - 1 - k] = static_cast<float>(-x);
    }
  }
  float operator()(uint64_t h) const {
    const float t = static_cast<float>(h >> 40) * (kSize * 0x1.0p-24f) - 0.5f;  // [-0.5, N-0.5)
    const float tc = std::clamp(t, 0.0f, static_cast<float>(kSize - 1));
    const int k = std::min(static_cast<int>(tc), kSize - 2);
    const float a = tc - k;
    return q_[k] + a * (q_[k + 1] - q_[k]);
  }

 private:
  float q_[kSize];
};

const NormalTable& Normals() {
  static const NormalTable kTable;  // immutable after construction (thread-safe static init)
  return kTable;
}

double ImageFocalPx(const DepthNoiseParams& p, int width) {
  if (p.image_focal_px > 0) {
    return p.image_focal_px;
  }
  return p.native_focal_px * width / p.native_width_px;
}

bool Valid(float z) { return z > 0.0f && std::isfinite(z); }

// keep * (1 - drop_prob), keep in 1/65535 units.
uint16_t Dropped(uint16_t keep, double drop_prob) {
  return static_cast<uint16_t>(std::lround(keep * std::clamp(1.0 - drop_prob, 0.0, 1.0)));
}

// Min and max of row v over a window of 2r+1 columns (clipped at the ends), with missing
// readings as 0 so that a window's min shows them. `clean` is scratch of the row's width.
void RowMinMax(const DepthImage& depth, int v, int r, float* clean, float* mn, float* mx) {
  const int w = depth.width();
  const float* z = &depth.at(0, v);
  for (int u = 0; u < w; ++u) {
    clean[u] = Valid(z[u]) ? z[u] : 0.0f;
  }
  auto window = [&](int u) {
    const int k0 = std::max(0, u - r), k1 = std::min(w - 1, u + r);
    float lo = clean[k0], hi = clean[k0];
    for (int k = k0 + 1; k <= k1; ++k) {
      lo = std::min(lo, clean[k]), hi = std::max(hi, clean[k]);
    }
    mn[u] = lo;
    mx[u] = hi;
  };
  if (r != 1 || w < 3) {
    for (int u = 0; u < w; ++u) {
      window(u);
    }
    return;
  }
  window(0);  // 3 taps in the interior: a loop the compiler vectorises
  for (int u = 1; u + 1 < w; ++u) {
    mn[u] = std::min(std::min(clean[u - 1], clean[u]), clean[u + 1]);
    mx[u] = std::max(std::max(clean[u - 1], clean[u]), clean[u + 1]);
  }
  window(w - 1);
}

// Edge flags by separable window min/max: a pixel is an edge pixel if a neighbour within r
// (Chebyshev) is missing or differs by more than jump_m. Rows of RowMinMax are kept in a
// ring of 2r+1 rows, so the scratch is O(width).
class EdgeFinder {
 public:
  EdgeFinder(const DepthImage& depth, int r, float jump_m)
      : depth_(depth),
        r_(r),
        jump_(jump_m),
        w_(depth.width()),
        clean_(w_),
        mn_((2 * r + 1) * w_),
        mx_((2 * r + 1) * w_) {}

  /** Edge flags of row v into edge[0, width); rows must be asked for in order 0, 1, ... */
  void Row(int v, uint8_t* edge) {
    const int h = depth_.height(), n = 2 * r_ + 1;
    for (; next_ <= std::min(v + r_, h - 1); ++next_) {
      const size_t slot = static_cast<size_t>(next_ % n) * w_;
      RowMinMax(depth_, next_, r_, clean_.data(), &mn_[slot], &mx_[slot]);
    }
    // The window's rows, min and max accumulated row by row (each pass vectorises).
    const int v0 = std::max(0, v - r_), v1 = std::min(h - 1, v + r_);
    float* lo = clean_.data();  // reused as the accumulator of mins
    std::copy_n(&mn_[static_cast<size_t>(v0 % n) * w_], w_, lo);
    hi_.assign(&mx_[static_cast<size_t>(v0 % n) * w_], &mx_[static_cast<size_t>(v0 % n) * w_] + w_);
    for (int k = v0 + 1; k <= v1; ++k) {
      const float* mn = &mn_[static_cast<size_t>(k % n) * w_];
      const float* mx = &mx_[static_cast<size_t>(k % n) * w_];
      for (int u = 0; u < w_; ++u) {
        lo[u] = std::min(lo[u], mn[u]), hi_[u] = std::max(hi_[u], mx[u]);
      }
    }
    const float* z = &depth_.at(0, v);
    for (int u = 0; u < w_; ++u) {
      edge[u] = (hi_[u] > z[u] + jump_) | (lo[u] < z[u] - jump_) | (lo[u] <= 0.0f);
    }
  }

 private:
  const DepthImage& depth_;
  const int r_;
  const float jump_;
  const int w_;
  std::vector<float> clean_, mn_, mx_, hi_;
  int next_ = 0;  // next row to fill into the ring
};

// Squared cosine of the incidence angle at interior pixel (u, v) as num / den, from central
// differences of depth: with P = z (x, y, 1) and a = z / f, the normal is
// (-z_u, -z_v, z_u x + z_v y + a) and n . P / z = a. The principal point is taken at the image
// center (the model sees no intrinsics). Needs the four neighbours valid (true off edges).
struct Cos2 {
  float num, den;
};
Cos2 IncidenceCos2(const DepthImage& depth, int u, int v, float inv_f) {
  const float z = depth.at(u, v);
  const float gx = 0.5f * (depth.at(u + 1, v) - depth.at(u - 1, v));
  const float gy = 0.5f * (depth.at(u, v + 1) - depth.at(u, v - 1));
  const float x = (u - 0.5f * (depth.width() - 1)) * inv_f;
  const float y = (v - 0.5f * (depth.height() - 1)) * inv_f;
  const float a = z * inv_f;
  const float t = gx * x + gy * y + a;
  return {a * a, (gx * gx + gy * gy + t * t) * (x * x + y * y + 1.0f)};
}

// Edge dropout and grazing-angle dropout, as keep probabilities.
void MarkEdgesAndGrazing(const DepthNoiseParams& p, const DepthImage& depth,
                         std::vector<uint16_t>& keep) {
  const int w = depth.width(), h = depth.height();
  const float inv_f = static_cast<float>(1.0 / ImageFocalPx(p, w));
  const bool grazing = p.grazing_start_deg < 90.0;
  const double start_rad = p.grazing_start_deg * std::numbers::pi / 180.0;
  const float cos2_start = static_cast<float>(std::cos(start_rad) * std::cos(start_rad));
  const uint16_t edge_keep = Dropped(kKeepAll, p.edge_dropout_prob);
  EdgeFinder edges(depth, p.edge_radius_px, static_cast<float>(p.edge_jump_m));
  std::vector<uint8_t> edge(w);
  for (int v = 0; v < h; ++v) {
    edges.Row(v, edge.data());
    uint16_t* k = &keep[static_cast<size_t>(v) * w];
    const float* z = &depth.at(0, v);
    for (int u = 0; u < w; ++u) {
      if (!Valid(z[u])) {
        continue;
      }
      if (edge[u]) {
        k[u] = edge_keep;
        continue;
      }
      if (!grazing || u == 0 || v == 0 || u + 1 == w || v + 1 == h) {
        continue;
      }
      const Cos2 c = IncidenceCos2(depth, u, v, inv_f);
      if (c.num >= cos2_start * c.den) {
        continue;  // the common case: no division
      }
      const double angle = std::acos(std::sqrt(static_cast<double>(c.num) / c.den));
      k[u] = Dropped(k[u], (angle - start_rad) / (std::numbers::pi / 2 - start_rad));
    }
  }
}

// The projector sits at x = side * baseline: a pixel is lit only if no nearer surface hides it
// from the projector. Along a row, its projector column is q(u) = side * u - d(u) (d the
// disparity in image pixels); a pixel is in shadow iff some pixel farther towards the
// projector side has a smaller q (that pixel is then necessarily nearer).
void MarkProjectorShadow(const DepthNoiseParams& p, const DepthImage& depth,
                         std::vector<uint16_t>& keep) {
  constexpr double kMarginPx = 0.5;  // against self-shadowing from discretisation
  const double fb = ImageFocalPx(p, depth.width()) * p.baseline_m;
  const int w = depth.width();
  for (int v = 0; v < depth.height(); ++v) {
    double q_min = std::numeric_limits<double>::infinity();
    for (int i = 0; i < w; ++i) {
      const int u = p.projector_side > 0 ? w - 1 - i : i;
      const float z = depth.at(u, v);
      if (!Valid(z)) {
        continue;
      }
      const double q = p.projector_side * u - fb / z;
      if (q > q_min + kMarginPx) {
        keep[static_cast<size_t>(v) * w + u] = 0;
      } else {
        q_min = std::min(q_min, q);
      }
    }
  }
}

}  // namespace

void DepthNoiseParams::Validate() const {
  if (!(baseline_m > 0 && baseline_m < 1)) {
    ThrowField("baseline_m", baseline_m, "(0, 1)");
  }
  if (!(native_focal_px > 0)) {
    ThrowField("native_focal_px", native_focal_px, "> 0");
  }
  if (native_width_px <= 0) {
    ThrowField("native_width_px", native_width_px, "> 0");
  }
  if (!(image_focal_px >= 0)) {
    ThrowField("image_focal_px", image_focal_px, ">= 0");
  }
  if (!(axial_noise_k_per_m >= 0 && axial_noise_k_per_m <= 0.05)) {
    ThrowField("axial_noise_k_per_m", axial_noise_k_per_m, "[0, 0.05]");
  }
  if (!(disparity_step_px >= 0 && disparity_step_px <= 4)) {
    ThrowField("disparity_step_px", disparity_step_px, "[0, 4]");
  }
  if (!(min_range_m >= 0)) {
    ThrowField("min_range_m", min_range_m, ">= 0");
  }
  if (!(max_range_m > min_range_m)) {
    ThrowField("max_range_m", max_range_m, "> min_range_m");
  }
  if (projector_side != 1 && projector_side != -1) {
    ThrowField("projector_side", projector_side, "+1 or -1");
  }
  if (!(edge_jump_m > 0)) {
    ThrowField("edge_jump_m", edge_jump_m, "> 0");
  }
  if (edge_radius_px < 1 || edge_radius_px > 5) {
    ThrowField("edge_radius_px", edge_radius_px, "[1, 5]");
  }
  auto check_prob = [](const char* name, double x) {
    if (!(x >= 0 && x <= 1)) {
      ThrowField(name, x, "[0, 1]");
    }
  };
  check_prob("edge_dropout_prob", edge_dropout_prob);
  check_prob("random_dropout_prob", random_dropout_prob);
  check_prob("translucent_keep_fraction", translucent_keep_fraction);
  if (!(translucent_noise_sigma_m >= 0)) {
    ThrowField("translucent_noise_sigma_m", translucent_noise_sigma_m, ">= 0");
  }
  if (!(grazing_start_deg > 0)) {
    ThrowField("grazing_start_deg", grazing_start_deg, "> 0");
  }
}

DepthErrorAt DepthErrorModel(const DepthNoiseParams& params, double z_m) {
  DepthErrorAt e;
  const double fb = params.native_focal_px * params.baseline_m;
  e.noise_sigma_m = params.axial_noise_k_per_m * z_m * z_m;
  e.quant_step_m = params.disparity_step_px * z_m * z_m / fb;
  e.total_sigma_m =
      std::sqrt(e.noise_sigma_m * e.noise_sigma_m + e.quant_step_m * e.quant_step_m / 12.0);
  return e;
}

void ApplyDepthModel(const DepthNoiseParams& params, const LabelImage& labels,
                     const std::vector<bool>& translucent_by_label, uint64_t seed,
                     DepthImage& depth_m) {
  if (!params.enabled) {
    return;
  }
  params.Validate();
  const bool have_labels = !labels.empty();
  if (have_labels && (labels.width() != depth_m.width() || labels.height() != depth_m.height())) {
    throw std::invalid_argument("ApplyDepthModel: labels are " + std::to_string(labels.width()) +
                                "x" + std::to_string(labels.height()) + " but depth_m is " +
                                std::to_string(depth_m.width()) + "x" +
                                std::to_string(depth_m.height()));
  }
  std::vector<uint16_t> keep(depth_m.size(), kKeepAll);
  MarkEdgesAndGrazing(params, depth_m, keep);
  if (params.projector_shadow) {
    MarkProjectorShadow(params, depth_m, keep);
  }

  const float fb = static_cast<float>(params.native_focal_px * params.baseline_m);  // z * d
  const float sigma_d = static_cast<float>(params.axial_noise_k_per_m * fb);
  const float step = static_cast<float>(params.disparity_step_px);
  const float inv_step = step > 0 ? 1.0f / step : 0.0f;
  const float z_min = static_cast<float>(params.min_range_m);
  const float z_max = static_cast<float>(params.max_range_m);
  const double keep_other = (1.0 - params.random_dropout_prob) / kKeepAll;
  // The depth of each quantised disparity level q * step, so the way back is a lookup.
  const int max_level = step > 0 ? static_cast<int>(fb / (std::max(z_min, 0.05f) * step)) + 8 : 0;
  std::vector<float> level_z(max_level + 1, 0.0f);
  for (int q = 1; q <= max_level; ++q) {
    level_z[q] = fb / (q * step);
  }
  const std::vector<uint8_t> translucent_lut(translucent_by_label.begin(),
                                             translucent_by_label.end());
  const NormalTable& normals = Normals();
  float* z = depth_m.data();
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const float zi = z[i];
    if (!(zi > 0.0f && zi >= z_min && zi <= z_max)) {  // also NaN
      z[i] = 0.0f;
      continue;
    }
    const bool translucent = have_labels && labels.data()[i] < translucent_lut.size() &&
                             translucent_lut[labels.data()[i]] != 0;
    // One hash per pixel: its low 32 bits decide the dropout, its top 24 draw the noise.
    const uint64_t hash = Hash(seed, i, 0);
    const double keep_prob =
        keep[i] * keep_other * (translucent ? params.translucent_keep_fraction : 1.0);
    if (static_cast<double>(hash & 0xFFFFFFFFull) * 0x1.0p-32 >= keep_prob) {
      z[i] = 0.0f;
      continue;
    }
    const float d = fb / zi + sigma_d * normals(hash);
    float z_out = 0.0f;
    if (step > 0) {
      // Truncating d / step + 0.5 rounds for d > -step / 2 (std::round is a libm call).
      const float qf = std::clamp(d * inv_step + 0.5f, 0.0f, static_cast<float>(max_level));
      const int q = static_cast<int>(qf);
      z_out = level_z[q];
    } else if (d > 0) {
      z_out = fb / d;
    }
    if (translucent) {
      z_out += static_cast<float>(params.translucent_noise_sigma_m) * normals(Hash(seed, i, 1));
    }
    z[i] = (z_out >= z_min && z_out <= z_max) ? z_out : 0.0f;
  }
}

}  // namespace tandem::sensor

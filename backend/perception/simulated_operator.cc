#include "perception/simulated_operator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "common/distance_transform.h"
#include "common/stopwatch.h"

namespace tandem::perception {
namespace {

void CheckSameSize(const Image<uint8_t>& mask, const Image<uint8_t>& truth) {
  if (mask.width() != truth.width() || mask.height() != truth.height() || mask.channels() != 1 ||
      truth.channels() != 1) {
    throw std::invalid_argument(
        "mask: " + std::to_string(mask.width()) + "x" + std::to_string(mask.height()) + "x" +
        std::to_string(mask.channels()) + " but truth is " + std::to_string(truth.width()) + "x" +
        std::to_string(truth.height()) + "x" + std::to_string(truth.channels()) +
        " (both must be 1-channel of one size)");
  }
}

}  // namespace

double MaskIoU(const Image<uint8_t>& mask, const Image<uint8_t>& truth) {
  CheckSameSize(mask, truth);
  size_t inter = 0, uni = 0;
  const auto& m = mask.vector();
  const auto& t = truth.vector();
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] == kTruthIgnore) continue;
    const bool p = m[i] != 0, g = t[i] == 255;
    inter += p && g;
    uni += p || g;
  }
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 1.0;
}

std::optional<PixelRect> TruthBox(const Image<uint8_t>& truth) {
  int x0 = truth.width(), y0 = truth.height(), x1 = -1, y1 = -1;
  for (int v = 0; v < truth.height(); ++v) {
    for (int u = 0; u < truth.width(); ++u) {
      if (truth.at(u, v) != 255) continue;
      x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
    }
  }
  if (x1 < 0) return std::nullopt;
  return PixelRect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

std::optional<Correction> ClickSimulator::Next(const Image<uint8_t>& mask,
                                               const Image<uint8_t>& truth) {
  CheckSameSize(mask, truth);
  const int w = truth.width(), h = truth.height();
  const int pw = w + 2, ph = h + 2;  // a one-pixel ring of "outside" around the image
  const size_t n = static_cast<size_t>(pw) * ph;
  f_.resize(n);
  d_.resize(n);
  v_.resize(std::max(pw, ph));
  z_.resize(std::max(pw, ph) + 1);
  // Far enough that (distance^2 + kFar) never wins over a real root, small enough for doubles.
  const int64_t kFar = int64_t{4} * (int64_t{pw} * pw + int64_t{ph} * ph);
  std::optional<Correction> best;
  int64_t best_d2 = 0;
  for (int k = 0; k < 2; ++k) {
    const bool fn = k == 0;
    bool any = false;
    std::fill(f_.begin(), f_.end(), 0);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const uint8_t t = truth.at(u, v);
        const bool p = mask.at(u, v) != 0;
        const bool error = fn ? (t == 255 && !p) : (t == 0 && p);
        if (error) {
          f_[static_cast<size_t>(v + 1) * pw + u + 1] = kFar;
          any = true;
        }
      }
    }
    if (!any) continue;
    // Columns, then rows (the transform separates).
    for (int x = 0; x < pw; ++x)
      SquaredDistance1d(&f_[x], ph, pw, &d_[x], pw, v_.data(), z_.data());
    for (int y = 0; y < ph; ++y) {
      const size_t row = static_cast<size_t>(y) * pw;
      SquaredDistance1d(&d_[row], pw, 1, &f_[row], 1, v_.data(), z_.data());
    }
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const int64_t d2 = f_[static_cast<size_t>(v + 1) * pw + u + 1];
        if (d2 > best_d2) {
          best_d2 = d2;
          best = Correction{fn ? StrokeLabel::kForeground : StrokeLabel::kBackground, u, v,
                            std::sqrt(static_cast<double>(d2))};
        }
      }
    }
  }
  return best;
}

void SimulatedOperatorParams::Validate() const {
  auto fail = [](const std::string& field, double value, const char* range) {
    throw std::invalid_argument("SimulatedOperatorParams." + field + " = " + std::to_string(value) +
                                " is out of range " + range);
  };
  if (box_margin_px < 0) fail("box_margin_px", box_margin_px, "[0, inf)");
  if (box_jitter_px < 0) fail("box_jitter_px", box_jitter_px, "[0, inf)");
  if (!(stroke_radius_px >= 0)) fail("stroke_radius_px", stroke_radius_px, "[0, inf)");
  if (!(target_iou > 0 && target_iou <= 1)) fail("target_iou", target_iou, "(0, 1]");
  if (max_strokes < 0) fail("max_strokes", max_strokes, "[0, inf)");
}

namespace {

// The truth box grown by the margin, each side jittered, clipped; at least 1 px, and never
// the whole image (that would leave no background).
PixelRect JitteredRect(const PixelRect& box, int width, int height,
                       const SimulatedOperatorParams& p, std::mt19937_64& rng) {
  auto jitter = [&] {
    const int span = 2 * p.box_jitter_px + 1;
    return static_cast<int>(rng() % static_cast<uint64_t>(span)) - p.box_jitter_px;
  };
  int x0 = box.x - p.box_margin_px + jitter();
  int y0 = box.y - p.box_margin_px + jitter();
  int x1 = box.x + box.width - 1 + p.box_margin_px + jitter();
  int y1 = box.y + box.height - 1 + p.box_margin_px + jitter();
  x0 = std::clamp(x0, 0, width - 1), x1 = std::clamp(x1, x0, width - 1);
  y0 = std::clamp(y0, 0, height - 1), y1 = std::clamp(y1, y0, height - 1);
  if (x0 == 0 && y0 == 0 && x1 == width - 1 && y1 == height - 1 && width > 2 && height > 2)
    x0 = y0 = 1, x1 = width - 2, y1 = height - 2;
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

SimulatedSelection SimulateSelection(SegmentationSession& session, const Image<uint8_t>& truth,
                                     SegmentationMode mode, const SimulatedOperatorParams& params,
                                     uint64_t seed, const CancelToken& cancel) {
  params.Validate();
  const int w = session.color().width(), h = session.color().height();
  if (truth.width() != w || truth.height() != h || truth.channels() != 1) {
    throw std::invalid_argument("truth: " + std::to_string(truth.width()) + "x" +
                                std::to_string(truth.height()) + " but the image is " +
                                std::to_string(w) + "x" + std::to_string(h));
  }
  const std::optional<PixelRect> box = TruthBox(truth);
  if (!box) throw std::invalid_argument("truth: no object pixel (255) to select");
  std::mt19937_64 rng(seed);
  SimulatedSelection out;
  out.request.rect = JitteredRect(*box, w, h, params, rng);
  out.request.mode = mode;
  ClickSimulator clicks;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    out.result = session.Segment(out.request, cancel);
    // The operator looks at the settled mask: a deferred refinement's polish included.
    if (std::optional<SegmentationResult> polished = session.Polish(cancel);
        polished && polished->status != SegmentationStatus::kCancelled) {
      out.result = std::move(*polished);
    }
    out.segment_ms += MsSince(t0);
    out.iou_trace.push_back(MaskIoU(out.result.mask, truth));
    out.reached = out.iou() >= params.target_iou;
    const bool usable = out.result.status == SegmentationStatus::kOk ||
                        out.result.status == SegmentationStatus::kEmpty;
    if (out.reached || !usable || out.strokes() >= params.max_strokes || cancel.cancelled()) break;
    const std::optional<Correction> c = clicks.Next(out.result.mask, truth);
    if (!c) break;
    const double radius = std::clamp(c->depth_px - 1.0, 0.0, params.stroke_radius_px);
    out.request.strokes.push_back({c->label, radius, {Eigen::Vector2d(c->u, c->v)}});
  }
  return out;
}

}  // namespace tandem::perception

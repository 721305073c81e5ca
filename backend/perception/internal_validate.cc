#include "perception/internal_validate.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "perception/graph_cut_segmenter.h"

namespace tandem::perception {
namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

template <typename T>
void RequireRange(const char* field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream os;
    os << value << " is outside [" << lo << ", " << hi << "]";
    Fail(std::string("params.") + field, os.str());
  }
}

std::string Size(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

void ValidateParams(const SegmentationParams& p) {
  RequireRange("gmm_components", p.gmm_components, 1, 32);
  RequireRange("iterations", p.iterations, 1, 100);
  RequireRange("convergence_fraction", p.convergence_fraction, 0.0, 1.0);
  RequireRange("smoothness", p.smoothness, 1e-6, 1e6);
  RequireRange("range_smoothness", p.range_smoothness, 1e-6, 1e6);
  RequireRange("color_variance_floor", p.color_variance_floor, 1e-6, 1e6);
  RequireRange("range_bin_m", p.range_bin_m, 1e-6, 1e3);
  RequireRange("range_prior_count", p.range_prior_count, 1e-9, 1e9);
  RequireRange("coarse_target_px", p.coarse_target_px, 0, 1 << 30);
  RequireRange("fine_max_px", p.fine_max_px, 0, 1 << 30);
  RequireRange("fine_iterations", p.fine_iterations, 1, 100);
  RequireRange("refine_model_iterations", p.refine_model_iterations, 0, 100);
  RequireRange("max_background_samples", p.max_background_samples, 100, 1 << 30);
  RequireRange("background_band", p.background_band, 0.0, 100.0);
  RequireRange("far_background_weight", p.far_background_weight, 0.0, 1.0);
  RequireRange("frame_border_fraction", p.frame_border_fraction, 0.0, 0.49);
  for (double scale : p.empty_retry_boundary_scales)
    RequireRange("empty_retry_boundary_scales", scale, 1e-6, 1.0);
  RequireRange("support_weight", p.support_weight, 0.0, 1e3);
  RequireRange("above_support_weight", p.above_support_weight, 0.0, 1e3);
  RequireRange("crossing_weight", p.crossing_weight, 0.0, 1e3);
  RequireRange("crease_sigmas", p.crease_sigmas, 0.0, 1e3);
  RequireRange("crossing_outside_fraction", p.crossing_outside_fraction, 1e-6, 100.0);
  RequireRange("seed_radius_px", p.seed_radius_px, 0.0, 1e4);
  RequireRange("seed_weight", p.seed_weight, 0.0, 1e3);
  RequireRange("seed_color_cost", p.seed_color_cost, 0.0, 1e3);
  RequireRange("seed_depth_cost", p.seed_depth_cost, 0.0, 1e6);
  RequireRange("color_weight", p.color_weight, 0.0, 1e3);
  RequireRange("range_weight", p.range_weight, 0.0, 1e3);
}

namespace internal {

void ValidateImages(const ImageRgb8& color, const DepthImage& depth_m) {
  if (color.empty() || color.channels() != 3) {
    Fail("color", "needs a non-empty 3-channel RGB image, got " +
                      Size(color.width(), color.height()) + " with " +
                      std::to_string(color.channels()) + " channels");
  }
  if (depth_m.empty()) return;
  if (depth_m.channels() != 1 || depth_m.width() != color.width() ||
      depth_m.height() != color.height()) {
    Fail("depth_m", Size(depth_m.width(), depth_m.height()) + " with " +
                        std::to_string(depth_m.channels()) +
                        " channels differs from the color image's " +
                        Size(color.width(), color.height()) + " with 1 channel");
  }
}

void ValidateRequest(const SegmentationRequest& request, int width, int height, bool has_depth) {
  const PixelRect& r = request.rect;
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || r.x > width - r.width ||
      r.y > height - r.height) {
    std::ostringstream os;
    os << "{x=" << r.x << ", y=" << r.y << ", width=" << r.width << ", height=" << r.height
       << "} needs a positive area inside the " << Size(width, height) << " image";
    Fail("rect", os.str());
  }
  for (size_t s = 0; s < request.strokes.size(); ++s) {
    const Stroke& stroke = request.strokes[s];
    const std::string name = "strokes[" + std::to_string(s) + "]";
    if (!(stroke.radius_px >= 0.0 && stroke.radius_px <= 1e4)) {
      Fail(name + ".radius_px", std::to_string(stroke.radius_px) + " is outside [0, 10000]");
    }
    if (stroke.points_px.empty()) Fail(name + ".points_px", "is empty");
    for (size_t k = 0; k < stroke.points_px.size(); ++k) {
      const Eigen::Vector2d& p = stroke.points_px[k];
      if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= width - 1.0 && p.y() <= height - 1.0)) {
        std::ostringstream os;
        os << "(" << p.x() << ", " << p.y() << ") is outside the " << Size(width, height)
           << " image";
        Fail(name + ".points_px[" + std::to_string(k) + "]", os.str());
      }
    }
  }
  if (request.mode != SegmentationMode::kColor && !has_depth) {
    Fail("mode", "range and color+range need a depth image; the session has none");
  }
}

}  // namespace internal
}  // namespace tandem::perception

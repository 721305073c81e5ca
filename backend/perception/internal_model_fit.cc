// GrabCut-style model learning for paper 000, eqs. (2) and (3).
#include <algorithm>
#include <cmath>

#include "perception/internal_graph_level.h"

namespace tandem::perception::internal {
namespace {

void LearnRange(const SegmentationParams& params, const DepthRange& range, const GraphLevel& level,
                Models* models) {
  if (!level.use_range || !range.any) return;
  models->fg_range =
      RangeHistogram(range.min_m, range.max_m, params.range_bin_m, params.range_prior_count);
  models->bg_range = models->fg_range;
  for (size_t i = 0; i < level.size(); ++i) {
    if (level.depth_m[i] <= 0.0f) continue;
    (level.fg[i] ? models->fg_range : models->bg_range).Add(level.depth_m[i]);
  }
  for (size_t j = 0; j < level.outside_depth_m.size(); ++j) {
    const float d = level.outside_depth_m[j];
    if (d > 0.0f && level.outside_weight[j] > 0.0f) {
      models->bg_range.Add(d, level.outside_weight[j]);
    }
  }
  models->fg_range.Finalize();
  models->bg_range.Finalize();
}

// Orchard-Bouman clusters of one label's colors, fitted.
ColorGmm InitialGmm(const SegmentationParams& params, const std::vector<float>& rgb,
                    const std::vector<float>& weights) {
  const size_t n = rgb.size() / 3;
  std::vector<uint8_t> comp(n);
  InitialComponents(rgb.data(), weights.data(), n, params.gmm_components, comp.data());
  GmmAccumulator acc(params.gmm_components);
  for (size_t i = 0; i < n; ++i) acc.Add(comp[i], &rgb[3 * i], weights[i]);
  return ColorGmm::Fit(acc, params.color_variance_floor);
}

}  // namespace

DepthRange FindDepthRange(const DepthImage& depth) {
  DepthRange r;
  for (float d : depth.vector()) {
    if (!(d > 0.0f) || !std::isfinite(d)) continue;
    if (!r.any) r.min_m = r.max_m = d;
    r.min_m = std::min<double>(r.min_m, d);
    r.max_m = std::max<double>(r.max_m, d);
    r.any = true;
  }
  return r;
}

void InitModels(const SegmentationParams& params, const DepthRange& range, GraphLevel* level,
                Models* models) {
  std::vector<float> fg_rgb, bg_rgb, fg_w, bg_w;
  for (size_t i = 0; i < level->size(); ++i) {
    auto& rgb = level->fg[i] ? fg_rgb : bg_rgb;
    rgb.insert(rgb.end(), &level->rgb[3 * i], &level->rgb[3 * i] + 3);
    (level->fg[i] ? fg_w : bg_w).push_back(1.0f);
  }
  bg_rgb.insert(bg_rgb.end(), level->outside_rgb.begin(), level->outside_rgb.end());
  bg_w.insert(bg_w.end(), level->outside_weight.begin(), level->outside_weight.end());
  models->fg_color = InitialGmm(params, fg_rgb, fg_w);
  models->bg_color = InitialGmm(params, bg_rgb, bg_w);
  LearnRange(params, range, *level, models);
}

bool LearnModels(const SegmentationParams& params, const DepthRange& range, const GraphLevel& level,
                 Models* models) {
  GmmAccumulator fg(params.gmm_components), bg(params.gmm_components);
  double fg_total = 0.0, bg_total = 0.0;
  for (size_t i = 0; i < level.size(); ++i) {
    if (level.fg[i]) {
      fg.Add(level.comp_fg[i], &level.rgb[3 * i]);
      fg_total += 1.0;
    } else {
      bg.Add(level.comp_bg[i], &level.rgb[3 * i]);
      bg_total += 1.0;
    }
  }
  // Outside samples take the component the current background model gives them.
  const size_t outside = level.outside_rgb.size() / 3;
  constexpr size_t kBatch = ColorGmm::kBatch;
  float cost[kBatch];
  uint8_t comp[kBatch];
  for (size_t j0 = 0; j0 < outside && !models->bg_color.empty(); j0 += kBatch) {
    const int m = static_cast<int>(std::min(kBatch, outside - j0));
    models->bg_color.CostBatch(&level.outside_rgb[3 * j0], m, cost, comp);
    for (int j = 0; j < m; ++j) {
      const float w = level.outside_weight[j0 + j];
      if (w <= 0.0f) continue;
      bg.Add(comp[j], &level.outside_rgb[3 * (j0 + j)], w);
      bg_total += w;
    }
  }
  if (fg_total <= 0.0 || bg_total <= 0.0) return false;
  models->fg_color = ColorGmm::Fit(fg, params.color_variance_floor);
  models->bg_color = ColorGmm::Fit(bg, params.color_variance_floor);
  LearnRange(params, range, level, models);
  return true;
}

}  // namespace tandem::perception::internal

// Regional and boundary terms of paper 000, eqs. (1)-(8), and the graph's capacities.
#include <algorithm>
#include <cmath>

#include "perception/internal_graph_level.h"
#include "perception/internal_lanes.h"

namespace tandem::perception::internal {
namespace {

constexpr int kForward[4] = {4, 5, 6, 7};  // (1,0) (-1,1) (0,1) (1,1): each pair once

bool InGrid(const GraphLevel& level, int x, int y) {
  return x >= 0 && y >= 0 && x < level.width && y < level.height;
}

float ColorDistSq(const GraphLevel& level, size_t i, size_t j) {
  const float* a = &level.rgb[3 * i];
  const float* b = &level.rgb[3 * j];
  const float dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return dr * dr + dg * dg + db * db;
}

// Pass 2's depth part: each pair with two depths gets eq. (7)'s B_d (range mode), eq. (8)'s
// sqrt(B_c^2 + B_d^2) (color + range), or with `depth_led` B_d as far as both depths are
// reliable and eq. (8) for the rest (SegmentationParams::depth_led_boundary). level->nlink
// holds B_c, level->edge_scratch the pairs' depth differences (-1: a depth is missing).
void CombineDepthBoundary(float beta_d, bool depth_led, GraphLevel* level) {
  std::vector<float>& link = level->nlink;
  const std::vector<float>& depth = level->edge_scratch;
  const int w = level->width;
  const bool range_only = level->mode == SegmentationMode::kRange;
  const bool weighted = depth_led && !range_only && !level->depth_weight.empty();
  for (size_t e = 0; e < link.size(); ++e) {
    const float diff = depth[e];
    if (diff < 0.0f) continue;
    const float bd = std::exp(-beta_d * diff);
    if (range_only || (depth_led && !weighted)) {
      link[e] = bd;
      continue;
    }
    const float both = std::sqrt(link[e] * link[e] + bd * bd);
    if (!weighted) {
      link[e] = both;
      continue;
    }
    const size_t i = e / 4;
    const int k = static_cast<int>(e % 4);
    const size_t j =
        static_cast<size_t>(static_cast<int>(i / w) + GridMaxFlow::kDy[kForward[k]]) * w +
        static_cast<size_t>(static_cast<int>(i % w) + GridMaxFlow::kDx[kForward[k]]);
    const float r = std::min(level->depth_weight[i], level->depth_weight[j]);
    link[e] = r * bd + (1.0f - r) * both;
  }
}

}  // namespace

void BuildBoundaryTerms(double smoothness, bool depth_led, GraphLevel* level) {
  const int w = level->width, h = level->height;
  const size_t n = level->size();
  // Pass 1, per neighbour pair (4 forward directions per pixel): |c_i - c_j|^2 into nlink and
  // |d_i - d_j| into `depth` (-1 where a depth is missing), with their means for
  // beta_c = 1 / (2 <|c_i - c_j|^2>) (GrabCut's contrast) and beta_d = 1 / (2 <|d_i - d_j|>).
  std::vector<float>& link = level->nlink;
  link.assign(4 * n, 0.0f);
  std::vector<float>& depth = level->edge_scratch;
  const bool range = level->use_range;
  if (range) depth.assign(4 * n, -1.0f);
  double color_sum = 0.0, depth_sum = 0.0;
  size_t color_n = 0, depth_n = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      for (int k = 0; k < 4; ++k) {
        const int qx = x + GridMaxFlow::kDx[kForward[k]], qy = y + GridMaxFlow::kDy[kForward[k]];
        if (!InGrid(*level, qx, qy)) continue;
        const size_t j = static_cast<size_t>(qy) * w + qx;
        const float d2 = ColorDistSq(*level, i, j);
        link[4 * i + k] = d2;
        color_sum += d2;
        ++color_n;
        if (range && level->depth_m[i] > 0.0f && level->depth_m[j] > 0.0f) {
          const float diff = std::fabs(level->depth_m[i] - level->depth_m[j]);
          depth[4 * i + k] = diff;
          depth_sum += diff;
          ++depth_n;
        }
      }
    }
  }
  const float beta_c = color_sum > 0.0 ? static_cast<float>(0.5 * color_n / color_sum) : 0.0f;
  const float beta_d = depth_sum > 0.0 ? static_cast<float>(0.5 * depth_n / depth_sum) : 0.0f;
  // Pass 2: B(z_i, z_j) of eqs. (5), (7), (8) for the level's mode (pairs without two valid
  // depths use the color term alone), times gamma over the pair's distance. Coarse levels
  // (scale > 1) weigh the boundary by 1/scale^2. Geometry says 1/scale (a level pixel stands
  // for scale^2 pixels, a level edge for scale pixel edges), but block means are less noisy
  // and their regional terms sharper; on the GrabCut benchmark 1/scale^2 gave 9.3% error
  // against 10.6% for 1/scale (README.md).
  ExpNegativeScaled(beta_c, link.data(), link.size());
  if (range) CombineDepthBoundary(beta_d, depth_led, level);
  const float gamma = static_cast<float>(smoothness / (level->scale * level->scale));
  const float diagonal = gamma / static_cast<float>(M_SQRT2);
  for (size_t i = 0; i < n; ++i) {
    link[4 * i + 0] *= gamma;
    link[4 * i + 1] *= diagonal;
    link[4 * i + 2] *= gamma;
    link[4 * i + 3] *= diagonal;
  }
  // Pairs leaving the grid: none. Directions (1,0) (-1,1) (0,1) (1,1) are k = 0..3.
  for (int y = 0; y < h; ++y) {
    const size_t left = 4 * (static_cast<size_t>(y) * w), right = left + 4 * (w - 1);
    link[left + 1] = 0.0f;
    link[right + 0] = link[right + 3] = 0.0f;
  }
  for (int x = 0; x < w; ++x) {
    const size_t i = 4 * (static_cast<size_t>(h - 1) * w + x);
    link[i + 1] = link[i + 2] = link[i + 3] = 0.0f;
  }
  level->graph.Reset(w, h);
  level->graph.SetForwardEdges(link.data());
  // More than all n-links of a pixel together (each B <= sqrt(2)): never worth cutting.
  level->hard_cap = 1.0f + gamma * static_cast<float>(M_SQRT2) * (4.0f + 4.0f / M_SQRT2);
}

void ComputeRegional(const Models& models, const SegmentationParams& params, GraphLevel* level) {
  const bool mixture = params.color_mixture_cost, sum = params.range_sum;
  const float range_weight = static_cast<float>(params.range_weight);
  const float color_weight = static_cast<float>(params.color_weight);
  const size_t n = level->size();
  level->cost_fg.resize(n);
  level->cost_bg.resize(n);
  level->comp_fg.resize(n);
  level->comp_bg.resize(n);
  const bool range_only = level->mode == SegmentationMode::kRange;
  constexpr size_t kBatch = ColorGmm::kBatch;
  for (size_t i0 = 0; i0 < n; i0 += kBatch) {
    const int m = static_cast<int>(std::min(kBatch, n - i0));
    const float* c = &level->rgb[3 * i0];
    if (mixture) {
      for (int j = 0; j < m; ++j) {
        level->cost_fg[i0 + j] = models.fg_color.MixtureCost(c + 3 * j, &level->comp_fg[i0 + j]);
        level->cost_bg[i0 + j] = models.bg_color.MixtureCost(c + 3 * j, &level->comp_bg[i0 + j]);
      }
    } else {
      models.fg_color.CostBatch(c, m, &level->cost_fg[i0], &level->comp_fg[i0]);
      models.bg_color.CostBatch(c, m, &level->cost_bg[i0], &level->comp_bg[i0]);
    }
  }
  for (size_t i = 0; i < n; ++i) {
    float rf = std::max(0.0f, level->cost_fg[i]);
    float rb = std::max(0.0f, level->cost_bg[i]);
    if (level->use_range && level->depth_m[i] > 0.0f) {
      // Eq. (4) with the range term weighted by the depth's reliability r (issue 13); in range
      // mode an unreliable depth hands over to the color term rather than to nothing.
      const float r = level->depth_weight.empty() ? 1.0f : level->depth_weight[i];
      const float df = r * models.fg_range.Cost(level->depth_m[i]);
      const float db = r * models.bg_range.Cost(level->depth_m[i]);
      if (range_only) {
        rf = df + (1.0f - r) * rf;
        rb = db + (1.0f - r) * rb;
      } else if (sum) {
        rf = color_weight * rf + range_weight * df;
        rb = color_weight * rb + range_weight * db;
      } else {
        rf = std::sqrt(rf * rf + df * df);
        rb = std::sqrt(rb * rb + db * db);
      }
    }
    if (!level->support_fg.empty()) {
      rf += level->support_fg[i];
      rb += level->support_bg[i];
    }
    if (!level->seed_fg.empty()) {
      rf += level->seed_fg[i];
      rb += level->seed_bg[i];
    }
    level->cost_fg[i] = rf;
    level->cost_bg[i] = rb;
  }
}

namespace {

void SetTerminalAt(int x, int y, size_t i, GraphLevel* level) {
  switch (level->hard[i]) {
    case kHardFg:
      level->graph.SetTerminal(x, y, level->hard_cap, 0.0f);
      break;
    case kHardBg:
      level->graph.SetTerminal(x, y, 0.0f, level->hard_cap);
      break;
    default:
      // Labelling i background cuts its source link, so that link carries R(background).
      level->graph.SetTerminal(x, y, level->cost_bg[i], level->cost_fg[i]);
  }
}

}  // namespace

void SetTerminal(int i, GraphLevel* level) {
  SetTerminalAt(i % level->width, i / level->width, static_cast<size_t>(i), level);
}

void SetTerminals(GraphLevel* level) {
  for (int y = 0; y < level->height; ++y) {
    const size_t row = static_cast<size_t>(y) * level->width;
    for (int x = 0; x < level->width; ++x) SetTerminalAt(x, y, row + x, level);
  }
}

double Energy(const GraphLevel& level) {
  const int w = level.width, h = level.height;
  double e = 0.0;
  for (size_t i = 0; i < level.size(); ++i) {
    if (level.hard[i] == kSoft) e += level.fg[i] ? level.cost_fg[i] : level.cost_bg[i];
  }
  // Pairs with different labels; the n-links of pairs leaving the grid are 0, so only the
  // index of the neighbour must stay inside (k = 1 at x = 0 and k = 0, 3 at x = w - 1 skip).
  for (int y = 0; y < h; ++y) {
    const uint8_t* fg = &level.fg[static_cast<size_t>(y) * w];
    const float* link = &level.nlink[4 * static_cast<size_t>(y) * w];
    const bool below = y + 1 < h;
    for (int x = 0; x < w; ++x) {
      const uint8_t f = fg[x];
      if (x + 1 < w && f != fg[x + 1]) e += link[4 * x + 0];
      if (!below) continue;
      if (x > 0 && f != fg[w + x - 1]) e += link[4 * x + 1];
      if (f != fg[w + x]) e += link[4 * x + 2];
      if (x + 1 < w && f != fg[w + x + 1]) e += link[4 * x + 3];
    }
  }
  return e;
}

}  // namespace tandem::perception::internal

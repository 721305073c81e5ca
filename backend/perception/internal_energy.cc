// Regional and boundary terms of paper 000, eqs. (1)-(8), and the graph's capacities.
#include <algorithm>
#include <cmath>

#include "perception/internal_graph_level.h"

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

// beta_c = 1 / (2 <|c_i - c_j|^2>) (GrabCut's contrast) and beta_d = 1 / (2 <|d_i - d_j|>)
// over the graph's neighbour pairs (pairs with both depths valid for beta_d).
void Contrast(const GraphLevel& level, double* beta_c, double* beta_d) {
  double color_sum = 0.0, depth_sum = 0.0;
  size_t color_n = 0, depth_n = 0;
  for (int y = 0; y < level.height; ++y) {
    for (int x = 0; x < level.width; ++x) {
      const size_t i = static_cast<size_t>(y) * level.width + x;
      for (int d : kForward) {
        const int qx = x + GridMaxFlow::kDx[d], qy = y + GridMaxFlow::kDy[d];
        if (!InGrid(level, qx, qy)) continue;
        const size_t j = static_cast<size_t>(qy) * level.width + qx;
        color_sum += ColorDistSq(level, i, j);
        ++color_n;
        if (level.use_range && level.depth_m[i] > 0.0f && level.depth_m[j] > 0.0f) {
          depth_sum += std::fabs(level.depth_m[i] - level.depth_m[j]);
          ++depth_n;
        }
      }
    }
  }
  *beta_c = color_sum > 0.0 ? 0.5 * color_n / color_sum : 0.0;
  *beta_d = depth_sum > 0.0 ? 0.5 * depth_n / depth_sum : 0.0;
}

// B(z_i, z_j) of eqs. (5), (7), (8) for the level's mode; pairs without two valid depths
// use the color term alone.
float Boundary(const GraphLevel& level, size_t i, size_t j, float beta_c, float beta_d) {
  const float bc = std::exp(-beta_c * ColorDistSq(level, i, j));
  if (!level.use_range || level.depth_m[i] <= 0.0f || level.depth_m[j] <= 0.0f) return bc;
  const float bd = std::exp(-beta_d * std::fabs(level.depth_m[i] - level.depth_m[j]));
  return level.mode == SegmentationMode::kRange ? bd : std::sqrt(bc * bc + bd * bd);
}

}  // namespace

void BuildBoundaryTerms(double smoothness, GraphLevel* level) {
  double beta_c = 0.0, beta_d = 0.0;
  Contrast(*level, &beta_c, &beta_d);
  // Coarse levels (scale > 1) weigh the boundary by 1/scale^2. Geometry says 1/scale (a level
  // pixel stands for scale^2 pixels, a level edge for scale pixel edges), but block means
  // are less noisy and their regional terms sharper; on the GrabCut benchmark 1/scale^2 gave
  // 9.3% error against 10.6% for 1/scale (README.md).
  const float gamma = static_cast<float>(smoothness / (level->scale * level->scale));
  level->graph.Reset(level->width, level->height);
  level->nlink.assign(4 * level->size(), 0.0f);
  for (int y = 0; y < level->height; ++y) {
    for (int x = 0; x < level->width; ++x) {
      const size_t i = static_cast<size_t>(y) * level->width + x;
      for (int k = 0; k < 4; ++k) {
        const int d = kForward[k];
        const int qx = x + GridMaxFlow::kDx[d], qy = y + GridMaxFlow::kDy[d];
        if (!InGrid(*level, qx, qy)) continue;
        const size_t j = static_cast<size_t>(qy) * level->width + qx;
        const float dist = (k == 0 || k == 2) ? 1.0f : static_cast<float>(M_SQRT2);
        const float w = gamma * Boundary(*level, i, j, beta_c, beta_d) / dist;
        level->nlink[4 * i + k] = w;
        level->graph.SetEdge(x, y, d, w, w);
      }
    }
  }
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
  for (size_t i = 0; i < n; ++i) {
    const float* c = &level->rgb[3 * i];
    float rf = mixture ? models.fg_color.MixtureCost(c, &level->comp_fg[i])
                       : models.fg_color.Cost(c, &level->comp_fg[i]);
    float rb = mixture ? models.bg_color.MixtureCost(c, &level->comp_bg[i])
                       : models.bg_color.Cost(c, &level->comp_bg[i]);
    rf = std::max(0.0f, rf);
    rb = std::max(0.0f, rb);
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
    level->cost_fg[i] = rf;
    level->cost_bg[i] = rb;
  }
}

void SetTerminal(int i, GraphLevel* level) {
  const int x = i % level->width, y = i / level->width;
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

double Energy(const GraphLevel& level) {
  double e = 0.0;
  for (int y = 0; y < level.height; ++y) {
    for (int x = 0; x < level.width; ++x) {
      const size_t i = static_cast<size_t>(y) * level.width + x;
      if (level.hard[i] == kSoft) e += level.fg[i] ? level.cost_fg[i] : level.cost_bg[i];
      for (int k = 0; k < 4; ++k) {
        const int qx = x + GridMaxFlow::kDx[kForward[k]], qy = y + GridMaxFlow::kDy[kForward[k]];
        if (!InGrid(level, qx, qy)) continue;
        if (level.fg[i] != level.fg[static_cast<size_t>(qy) * level.width + qx]) {
          e += level.nlink[4 * i + k];
        }
      }
    }
  }
  return e;
}

}  // namespace tandem::perception::internal

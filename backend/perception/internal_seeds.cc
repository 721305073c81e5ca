// Strokes that reach further than their brush (issue 13, item 2): a click on a missed part
// also argues for the pixels joined to it by a path of similar color (geodesic growth).
#include <algorithm>
#include <cmath>
#include <vector>

#include "perception/internal_graph_level.h"

namespace tandem::perception::internal {

void ClearSeedBias(GraphLevel* level, std::vector<int>* changed) {
  const bool costs = level->cost_fg.size() == level->seed_fg.size();
  for (size_t i = 0; i < level->seed_fg.size(); ++i) {
    if (level->seed_fg[i] == 0.0f && level->seed_bg[i] == 0.0f) continue;
    if (costs) {
      level->cost_fg[i] -= level->seed_fg[i];
      level->cost_bg[i] -= level->seed_bg[i];
    }
    if (changed) changed->push_back(static_cast<int>(i));
  }
  level->seed_fg.clear();
  level->seed_bg.clear();
}

void AddSeedBias(const std::vector<Stroke>& strokes, size_t first, const SegmentationParams& params,
                 GraphLevel* level, std::vector<int>* raised) {
  if (params.seed_radius_px <= 0.0 || params.seed_weight <= 0.0 || first >= strokes.size()) return;
  const size_t n = level->size();
  if (level->seed_fg.size() != n) {
    level->seed_fg.assign(n, 0.0f);
    level->seed_bg.assign(n, 0.0f);
  }
  const int w = level->width, h = level->height;
  const double s = level->scale;
  const float radius = static_cast<float>(params.seed_radius_px / s);
  // Range mode measures the path in depth alone, color + range in both.
  const float color_cost = level->mode == SegmentationMode::kRange && level->use_range
                               ? 0.0f
                               : static_cast<float>(params.seed_color_cost);
  const float depth_cost = level->use_range ? static_cast<float>(params.seed_depth_cost) : 0.0f;
  constexpr float kInf = 3.4e38f;
  std::vector<float> dist(n, kInf);
  std::vector<int> touched;
  // Dial's bucket queue: every step costs >= 1, so with buckets 1 wide a node's distance is
  // final when its bucket comes up (nodes in one bucket cannot improve each other).
  std::vector<std::vector<int>> buckets(static_cast<size_t>(std::ceil(radius)) + 1);
  for (size_t k = first; k < strokes.size(); ++k) {
    const Stroke& stroke = strokes[k];
    for (int t : touched) dist[t] = kInf;
    touched.clear();
    const uint8_t mine = stroke.label == StrokeLabel::kForeground ? kHardFg : kHardBg;
    std::vector<float>& bias = mine == kHardFg ? level->seed_bg : level->seed_fg;
    // The regional terms include the bias once they exist (ComputeRegional adds it).
    std::vector<float>& cost = mine == kHardFg ? level->cost_bg : level->cost_fg;
    const bool costs = cost.size() == n;
    // Sources: the pixels of the stroke's label within its brush around its points.
    const double reach = std::max(stroke.radius_px / s, 0.5) + 1.0;
    for (const Eigen::Vector2d& p : stroke.points_px) {
      const double cx = (p.x() - level->x0 + 0.5) / s - 0.5;
      const double cy = (p.y() - level->y0 + 0.5) / s - 0.5;
      const int y0 = std::max(0, static_cast<int>(std::floor(cy - reach)));
      const int y1 = std::min(h - 1, static_cast<int>(std::ceil(cy + reach)));
      const int x0 = std::max(0, static_cast<int>(std::floor(cx - reach)));
      const int x1 = std::min(w - 1, static_cast<int>(std::ceil(cx + reach)));
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const int i = y * w + x;
          if (level->hard[i] != mine || dist[i] == 0.0f) continue;
          if (dist[i] == kInf) touched.push_back(i);
          dist[i] = 0.0f;
          buckets[0].push_back(i);
        }
      }
    }
    for (size_t bucket = 0; bucket < buckets.size(); ++bucket) {
      for (size_t k2 = 0; k2 < buckets[bucket].size(); ++k2) {
        const int i = buckets[bucket][k2];
        const float d = dist[i];
        if (static_cast<size_t>(d) != bucket) continue;  // moved to a nearer bucket since
        const float b = static_cast<float>(params.seed_weight) * (1.0f - d / radius);
        if (b > bias[i]) {
          if (costs) cost[i] += b - bias[i];
          bias[i] = b;
          if (raised) raised->push_back(i);
        }
        const int x = i % w, y = i / w;
        const float* a = &level->rgb[3 * static_cast<size_t>(i)];
        for (int e = 0; e < 8; ++e) {
          const int qx = x + GridMaxFlow::kDx[e], qy = y + GridMaxFlow::kDy[e];
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const int q = qy * w + qx;
          if (level->hard[q] != kSoft) continue;
          const float* c = &level->rgb[3 * static_cast<size_t>(q)];
          const float dr = a[0] - c[0], dg = a[1] - c[1], db = a[2] - c[2];
          const float step =
              (GridMaxFlow::kDx[e] != 0 && GridMaxFlow::kDy[e] != 0) ? 1.41421356f : 1.0f;
          float nd = d + step + color_cost * std::sqrt(dr * dr + dg * dg + db * db);
          if (depth_cost > 0.0f) {
            const float zi = level->depth_m[i], zq = level->depth_m[q];
            // A pixel without depth is a step of unknown depth: as far as the radius.
            nd += zi > 0.0f && zq > 0.0f ? depth_cost * std::fabs(zi - zq) : radius;
          }
          if (nd >= radius || nd >= dist[q]) continue;
          if (dist[q] == kInf) touched.push_back(q);
          dist[q] = nd;
          buckets[static_cast<size_t>(nd)].push_back(q);
        }
      }
      buckets[bucket].clear();
    }
  }
}

}  // namespace tandem::perception::internal

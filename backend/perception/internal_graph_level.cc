#include "perception/internal_graph_level.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace tandem::perception::internal {
namespace {

PixelRect Union(const PixelRect& a, const PixelRect& b) {
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width);
  const int y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect Clip(const PixelRect& r, int width, int height) {
  const int x0 = std::clamp(r.x, 0, width), y0 = std::clamp(r.y, 0, height);
  const int x1 = std::clamp(r.x + r.width, 0, width), y1 = std::clamp(r.y + r.height, 0, height);
  return {x0, y0, x1 - x0, y1 - y0};
}

bool Inside(const PixelRect& r, double u, double v) {
  return u >= r.x && v >= r.y && u < r.x + r.width && v < r.y + r.height;
}

// Squared distance from (u, v) to the segment a-b.
double SegmentDistanceSq(double u, double v, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a, ap = Eigen::Vector2d(u, v) - a;
  const double len_sq = ab.squaredNorm();
  const double t = len_sq > 0.0 ? std::clamp(ap.dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (ap - t * ab).squaredNorm();
}

// Paints one stroke segment (level coordinates) into `hard`.
void PaintSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius, uint8_t value,
                  GraphLevel* level, std::vector<int>* changed) {
  const int u0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - radius)));
  const int v0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - radius)));
  const int u1 =
      std::min(level->width - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + radius)));
  const int v1 =
      std::min(level->height - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + radius)));
  const double r_sq = radius * radius;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      if (SegmentDistanceSq(u, v, a, b) > r_sq) continue;
      uint8_t& h = level->hard[v * level->width + u];
      if (changed && h != value) changed->push_back(v * level->width + u);
      h = value;
    }
  }
}

void PaintStroke(const Stroke& stroke, GraphLevel* level, std::vector<int>* changed) {
  const double s = level->scale;
  const double radius = std::max(stroke.radius_px / s, 0.5);
  const uint8_t value = stroke.label == StrokeLabel::kForeground ? kHardFg : kHardBg;
  auto to_level = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d((p.x() - level->x0 + 0.5) / s - 0.5,
                           (p.y() - level->y0 + 0.5) / s - 0.5);
  };
  const auto& pts = stroke.points_px;
  if (pts.size() == 1) {
    PaintSegment(to_level(pts[0]), to_level(pts[0]), radius, value, level, changed);
  }
  for (size_t k = 0; k + 1 < pts.size(); ++k) {
    PaintSegment(to_level(pts[k]), to_level(pts[k + 1]), radius, value, level, changed);
  }
}

// Full-resolution coordinates of the centers of the level's columns (u) and rows (v), each
// clamped into its block (the last block may be cut short by the graph's edge).
void BlockCenters(const GraphLevel& level, const PixelRect& graph, std::vector<int>* u,
                  std::vector<int>* v) {
  u->resize(level.width);
  v->resize(level.height);
  auto center = [&](int origin, int i, int end) {
    return static_cast<int>(
        std::floor(std::min(origin + (i + 0.5) * level.scale - 0.5, end - 1.0)));
  };
  for (int x = 0; x < level.width; ++x) (*u)[x] = center(level.x0, x, graph.x + graph.width);
  for (int y = 0; y < level.height; ++y) (*v)[y] = center(level.y0, y, graph.y + graph.height);
}

bool StrokesEqual(const Stroke& a, const Stroke& b) {
  return a.label == b.label && a.radius_px == b.radius_px && a.points_px == b.points_px;
}

}  // namespace

GraphRegion ComputeRegion(const ImageRgb8& color, const SegmentationRequest& request, int ring_px) {
  GraphRegion region;
  region.unknown = request.rect;
  for (const Stroke& stroke : request.strokes) {
    if (stroke.label != StrokeLabel::kForeground) continue;
    const int r = static_cast<int>(std::ceil(stroke.radius_px));
    for (const Eigen::Vector2d& p : stroke.points_px) {
      const PixelRect disc{static_cast<int>(std::floor(p.x())) - r,
                           static_cast<int>(std::floor(p.y())) - r, 2 * r + 2, 2 * r + 2};
      region.unknown = Union(region.unknown, Clip(disc, color.width(), color.height()));
    }
  }
  const PixelRect& u = region.unknown;
  region.graph = Clip({u.x - ring_px, u.y - ring_px, u.width + 2 * ring_px, u.height + 2 * ring_px},
                      color.width(), color.height());
  return region;
}

std::vector<int> RasterizeHard(const GraphRegion& region, const std::vector<Stroke>& strokes,
                               GraphLevel* level) {
  std::vector<uint8_t> old;
  old.swap(level->hard);
  level->hard.assign(level->size(), kSoft);
  std::vector<int> cu, cv;
  BlockCenters(*level, region.graph, &cu, &cv);
  const PixelRect& unknown = region.unknown;
  for (int y = 0; y < level->height; ++y) {
    uint8_t* row = &level->hard[static_cast<size_t>(y) * level->width];
    const bool row_inside = cv[y] >= unknown.y && cv[y] < unknown.y + unknown.height;
    for (int x = 0; x < level->width; ++x) {
      if (!row_inside || cu[x] < unknown.x || cu[x] >= unknown.x + unknown.width) row[x] = kHardBg;
    }
  }
  for (const Stroke& stroke : strokes) PaintStroke(stroke, level, nullptr);
  std::vector<int> changed;
  for (size_t i = 0; i < level->size(); ++i) {
    if (old.size() != level->size() || old[i] != level->hard[i])
      changed.push_back(static_cast<int>(i));
  }
  return changed;
}

std::optional<std::vector<int>> PaintAddedStrokes(const std::vector<Stroke>& before,
                                                  const std::vector<Stroke>& now,
                                                  GraphLevel* level) {
  if (now.size() < before.size() || level->hard.size() != level->size()) return std::nullopt;
  for (size_t k = 0; k < before.size(); ++k) {
    if (!StrokesEqual(before[k], now[k])) return std::nullopt;
  }
  std::vector<int> changed;
  for (size_t k = before.size(); k < now.size(); ++k) PaintStroke(now[k], level, &changed);
  return changed;
}

void BuildLevel(const ImageRgb8& color, const DepthImage& depth, const GraphRegion& region,
                const SegmentationRequest& request, int scale, GraphLevel* level) {
  const PixelRect& g = region.graph;
  level->scale = scale;
  level->x0 = g.x;
  level->y0 = g.y;
  level->width = (g.width + scale - 1) / scale;
  level->height = (g.height + scale - 1) / scale;
  level->mode = request.mode;
  level->use_range = request.mode != SegmentationMode::kColor && !depth.empty();
  const size_t n = level->size();
  level->rgb.assign(3 * n, 0.0f);
  level->depth_m.assign(level->use_range ? n : 0, 0.0f);
  level->fg.assign(n, 0);
  std::vector<int> cu, cv;
  BlockCenters(*level, g, &cu, &cv);
  for (int y = 0; y < level->height; ++y) {
    const int v0 = g.y + y * scale, v1 = std::min(v0 + scale, g.y + g.height);
    for (int x = 0; x < level->width; ++x) {
      const int u0 = g.x + x * scale, u1 = std::min(u0 + scale, g.x + g.width);
      float sum[3] = {0, 0, 0};
      for (int v = v0; v < v1; ++v) {
        const uint8_t* px = &color.at(u0, v);
        for (int u = u0; u < u1; ++u, px += 3) {
          sum[0] += px[0];
          sum[1] += px[1];
          sum[2] += px[2];
        }
      }
      const float inv = 1.0f / static_cast<float>((v1 - v0) * (u1 - u0));
      const size_t i = static_cast<size_t>(y) * level->width + x;
      for (int c = 0; c < 3; ++c) level->rgb[3 * i + c] = sum[c] * inv;
      if (level->use_range) level->depth_m[i] = depth.at(cu[x], cv[y]);
      level->fg[i] = Inside(region.unknown, cu[x], cv[y]) ? 1 : 0;
    }
  }
  level->hard.clear();
  RasterizeHard(region, request.strokes, level);
  for (size_t i = 0; i < n; ++i) {
    if (level->hard[i] != kSoft) level->fg[i] = level->hard[i] == kHardFg ? 1 : 0;
  }
}

void SampleOutside(const ImageRgb8& color, const DepthImage& depth, const PixelRect& graph,
                   const SegmentationParams& params, GraphLevel* level) {
  level->outside_rgb.clear();
  level->outside_depth_m.clear();
  level->outside_weight.clear();
  const double total = static_cast<double>(color.width()) * color.height() -
                       static_cast<double>(graph.width) * graph.height;
  if (total <= 0.0) return;
  const int step =
      std::max(1, static_cast<int>(std::ceil(std::sqrt(total / params.max_background_samples))));
  const int b =
      static_cast<int>(std::lround(params.background_band * 0.5 * (graph.width + graph.height)));
  const PixelRect band{graph.x - b, graph.y - b, graph.width + 2 * b, graph.height + 2 * b};
  const float near_w = static_cast<float>(step * step) / (level->scale * level->scale);
  const float far_w = b > 0 ? near_w * static_cast<float>(params.far_background_weight) : near_w;
  for (int v = step / 2; v < color.height(); v += step) {
    for (int u = step / 2; u < color.width(); u += step) {
      if (Inside(graph, u, v)) continue;
      const uint8_t* px = &color.at(u, v);
      level->outside_rgb.insert(level->outside_rgb.end(),
                                {float(px[0]), float(px[1]), float(px[2])});
      level->outside_weight.push_back(Inside(band, u, v) ? near_w : far_w);
      if (level->use_range) level->outside_depth_m.push_back(depth.at(u, v));
    }
  }
}

}  // namespace tandem::perception::internal

#include "app/selection_outline.h"

#include <stdexcept>

namespace tandem::app {
namespace {

// Directions of a pixel edge, y down: 0 = +x, 1 = +y, 2 = -x, 3 = -y.
constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, 1, 0, -1};

// The directed pixel edges between object and background, object on the right of each (so a
// lone pixel is walked clockwise on screen), indexed by their start corner.
class EdgeGrid {
 public:
  EdgeGrid(const Image<uint8_t>& mask, uint8_t threshold)
      : w_(mask.width() + 1), out_(static_cast<size_t>(w_) * (mask.height() + 1), 0) {
    const auto on = [&](int u, int v) { return mask.Contains(u, v) && mask.at(u, v) >= threshold; };
    for (int v = 0; v < mask.height(); ++v) {
      for (int u = 0; u < mask.width(); ++u) {
        if (!on(u, v)) continue;
        if (!on(u, v - 1)) Add(u, v, 0);
        if (!on(u + 1, v)) Add(u + 1, v, 1);
        if (!on(u, v + 1)) Add(u + 1, v + 1, 2);
        if (!on(u - 1, v)) Add(u, v + 1, 3);
      }
    }
  }
  size_t corners() const { return out_.size(); }
  int width() const { return w_; }
  // Bits 0-3: outgoing edges; bits 4-7: the same edges once traced.
  bool HasUntraced(size_t c, int d) const {
    return (out_[c] >> d & 1) && !(out_[c] >> (4 + d) & 1);
  }
  void MarkTraced(size_t c, int d) { out_[c] |= static_cast<uint8_t>(1 << (4 + d)); }
  // The edge leaving corner c after arriving in direction d. At a saddle (two object pixels
  // touching diagonally) turn left, which keeps both pixels on one ring (8-connectivity).
  int Next(size_t c, int d) const {
    const int bits = out_[c] & 0xF;
    if (bits & (bits - 1)) return (d + 3) % 4;
    for (int k = 0; k < 4; ++k) {
      if (bits >> k & 1) return k;
    }
    return -1;
  }

 private:
  void Add(int i, int j, int d) {
    out_[static_cast<size_t>(j) * w_ + i] |= static_cast<uint8_t>(1 << d);
  }
  int w_;
  std::vector<uint8_t> out_;
};

// Follows one ring from the untraced edge (start, d0); returns its direction-change corners.
std::vector<Eigen::Vector2i> TraceRing(EdgeGrid& grid, size_t start, int d0) {
  std::vector<Eigen::Vector2i> corners;
  size_t c = start;
  int d = d0;
  while (true) {
    grid.MarkTraced(c, d);
    const int i = static_cast<int>(c % grid.width()) + kDx[d];
    const int j = static_cast<int>(c / grid.width()) + kDy[d];
    c = static_cast<size_t>(j) * grid.width() + i;
    const int next = grid.Next(c, d);
    if (next < 0)
      throw std::logic_error("outline: open ring at corner (" + std::to_string(i) + ", " +
                             std::to_string(j) + ")");
    if (next != d) corners.emplace_back(i, j);
    if (c == start && next == d0) break;
    d = next;
  }
  return corners;
}

}  // namespace

double SignedArea(const OutlineRing& ring) {
  double twice = 0;
  const size_t n = ring.points.size();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2i& a = ring.points[k];
    const Eigen::Vector2i& b = ring.points[(k + 1) % n];
    twice += static_cast<double>(a.x()) * b.y() - static_cast<double>(b.x()) * a.y();
  }
  return twice / 2;
}

Outline TraceOutline(const Image<uint8_t>& mask, const OutlineParams& params) {
  if (mask.channels() != 1) {
    throw std::invalid_argument("mask: must have 1 channel, has " +
                                std::to_string(mask.channels()));
  }
  Outline outline;
  if (mask.empty()) return outline;
  EdgeGrid grid(mask, params.threshold);
  size_t vertices = 0;
  for (size_t c = 0; c < grid.corners(); ++c) {
    for (int d = 0; d < 4; ++d) {
      if (!grid.HasUntraced(c, d)) continue;
      OutlineRing ring;
      ring.points = TraceRing(grid, c, d);
      ring.hole = SignedArea(ring) < 0;
      vertices += ring.points.size();
      if (vertices > params.max_vertices) {
        outline.truncated = true;
        return outline;
      }
      outline.rings.push_back(std::move(ring));
    }
  }
  return outline;
}

}  // namespace tandem::app

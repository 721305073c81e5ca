// Depth cues for real sensors (issue 13, item 1): how far each depth can be trusted, and the
// support plane under the rectangle as background evidence. Deviations from paper 000's
// eqs. (3), (4) and (8); their measured effect is in README.md.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "perception/internal_graph_level.h"
#include "perception/internal_union_find.h"

namespace tandem::perception::internal {
namespace {

struct DepthPoint {
  float u, v, z;
};

// Inlier tolerance of the plane test at depth z: three sigmas of the sensor's noise, at least
// 6 mm (a table's own unevenness and the plane's error away from where it was fitted).
double Tolerance(double z) { return std::max(0.006, 3.0 * DepthSigma(z)); }

bool PlaneThrough(const DepthPoint& p, const DepthPoint& q, const DepthPoint& r,
                  Eigen::Vector3d* x) {
  Eigen::Matrix3d m;
  m << p.u, p.v, 1.0, q.u, q.v, 1.0, r.u, r.v, 1.0;
  const double det = m.determinant();
  if (std::fabs(det) < 1e-3) return false;  // (nearly) collinear in the image
  *x = m.inverse() * Eigen::Vector3d(1.0 / p.z, 1.0 / q.z, 1.0 / r.z);
  return true;
}

struct PlaneScore {
  int inliers = 0, behind = 0;
};

PlaneScore Score(const Eigen::Vector3d& x, const std::vector<DepthPoint>& pts, size_t step) {
  PlaneScore s;
  for (size_t i = 0; i < pts.size(); i += step) {
    const DepthPoint& p = pts[i];
    const double w = x[0] * p.u + x[1] * p.v + x[2];
    if (w <= 1e-6) continue;
    const double dz = p.z - 1.0 / w, tol = Tolerance(p.z);
    if (std::fabs(dz) < tol) {
      ++s.inliers;
    } else if (dz > tol) {
      ++s.behind;
    }
  }
  return s;
}

// Least squares in inverse depth with weights z^4, so that residuals are in depth units
// (dz ~ z^2 dw) over the inliers of x.
Eigen::Vector3d Refine(const Eigen::Vector3d& x, const std::vector<DepthPoint>& pts) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (const DepthPoint& p : pts) {
    const double w = x[0] * p.u + x[1] * p.v + x[2];
    if (w <= 1e-6 || std::fabs(p.z - 1.0 / w) >= Tolerance(p.z)) continue;
    const Eigen::Vector3d a(p.u, p.v, 1.0);
    const double wt = std::pow(static_cast<double>(p.z), 4);
    ata += wt * a * a.transpose();
    atb += wt * a / p.z;
    ++n;
  }
  if (n < 3) return x;
  const Eigen::Vector3d y = ata.ldlt().solve(atb);
  return y.allFinite() ? y : x;
}

// `rect` grown by fx times its width and fy times its height on each side, clipped to the
// image: [u0, u1) x [v0, v1).
struct Window {
  int u0, v0, u1, v1;
};
Window Grown(const PixelRect& rect, double fx, double fy, int width, int height) {
  const int gx = static_cast<int>(fx * rect.width), gy = static_cast<int>(fy * rect.height);
  return {std::max(0, rect.x - gx), std::max(0, rect.y - gy),
          std::min(width, rect.x + rect.width + gx), std::min(height, rect.y + rect.height + gy)};
}

// Sampling stride that brings the window to about `target` samples.
int StrideFor(const Window& w, double target) {
  const double area = static_cast<double>(w.u1 - w.u0) * (w.v1 - w.v0);
  return std::max(1, static_cast<int>(std::ceil(std::sqrt(area / target))));
}

// Concave creases (issue 13): samples of `map`'s grid (those with parent >= 0) where the
// inverse depth, 3x3-averaged, has a second difference w(x + ke) + w(x - ke) - 2 w(x) above
// `sigmas` times its noise along any of 4 directions get parent -1 (they join no surface). A
// plane has w affine in (u, v); a concave 3D edge (an object on or against another) is a
// valley of w, a convex one (a box's own edge) a ridge.
void RemoveCreases(const DepthImage& depth, const CrossingMap& map, double sigmas,
                   std::vector<int32_t>* parent) {
  const int w = map.window.width, h = map.window.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<float> inv(n, 0.0f), mean(n, 0.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float d = depth.at(map.window.x + x * map.stride, map.window.y + y * map.stride);
      if (d > 0.0f && std::isfinite(d)) inv[static_cast<size_t>(y) * w + x] = 1.0f / d;
    }
  }
  // 3x3 means of the valid samples, separably: horizontal sums and counts, then vertical.
  std::vector<float> row_sum(n, 0.0f);
  std::vector<uint8_t> row_count(n, 0);
  for (int y = 0; y < h; ++y) {
    const size_t r = static_cast<size_t>(y) * w;
    for (int x = 1; x + 1 < w; ++x) {
      float sum = 0.0f;
      uint8_t k = 0;
      for (int dx = -1; dx <= 1; ++dx) {
        const float q = inv[r + x + dx];
        sum += q;
        k += q > 0.0f;
      }
      row_sum[r + x] = sum, row_count[r + x] = k;
    }
  }
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const int k = row_count[i - w] + row_count[i] + row_count[i + w];
      if (k >= 5) mean[i] = (row_sum[i - w] + row_sum[i] + row_sum[i + w]) / static_cast<float>(k);
    }
  }
  const int b = std::max(1, static_cast<int>(std::lround(4.0 / map.stride)));
  constexpr int kDx[4] = {1, 0, 1, 1}, kDy[4] = {0, 1, 1, -1};
  std::vector<size_t> crease;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if ((*parent)[i] < 0 || !(mean[i] > 0.0f)) continue;
      const double z = 1.0 / mean[i];
      // Noise of w + w - 2 w of 3x3 means: sqrt(6) / 3 of one pixel's sigma(z) / z^2.
      const double limit = sigmas * 0.82 * DepthSigma(z) / (z * z);
      for (int k = 0; k < 4; ++k) {
        const int ax = x + b * kDx[k], ay = y + b * kDy[k], cx = x - b * kDx[k],
                  cy = y - b * kDy[k];
        if (ax < 0 || ay < 0 || ax >= w || ay >= h || cx < 0 || cy < 0 || cx >= w || cy >= h)
          continue;
        const float wa = mean[static_cast<size_t>(ay) * w + ax];
        const float wc = mean[static_cast<size_t>(cy) * w + cx];
        if (wa > 0.0f && wc > 0.0f && wa + wc - 2.0 * mean[i] > limit) {
          crease.push_back(i);
          break;
        }
      }
    }
  }
  for (size_t i : crease) (*parent)[i] = -1;
}

}  // namespace

double DepthSigma(double z_m) {
  const double d = z_m - 0.4;
  return 0.0012 + 0.0019 * d * d;
}

SupportPlane FitSupportPlane(const DepthImage& depth, const PixelRect& rect) {
  SupportPlane plane;
  if (depth.empty()) return plane;
  const Window win = Grown(rect, 0.5, 0.5, depth.width(), depth.height());
  const int stride = StrideFor(win, 20000.0);
  std::vector<DepthPoint> pts;
  for (int v = win.v0; v < win.v1; v += stride) {
    for (int u = win.u0; u < win.u1; u += stride) {
      const float z = depth.at(u, v);
      if (z > 0.0f && std::isfinite(z)) pts.push_back({float(u), float(v), z});
    }
  }
  if (pts.size() < 50) return plane;
  // Hypotheses are scored on about 2000 points, the best refined and scored on all.
  const size_t step = std::max<size_t>(1, pts.size() / 2000);
  std::mt19937 rng(1);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  int best_score = -1;
  for (int it = 0; it < 300; ++it) {
    Eigen::Vector3d x;
    if (!PlaneThrough(pts[pick(rng)], pts[pick(rng)], pts[pick(rng)], &x)) continue;
    const PlaneScore s = Score(x, pts, step);
    const int score = s.inliers - s.behind;
    if (score > best_score) best_score = score, best = x;
  }
  if (best_score <= 0) return plane;
  best = Refine(Refine(best, pts), pts);
  const PlaneScore s = Score(best, pts, 1);
  plane.a = best[0], plane.b = best[1], plane.c = best[2];
  plane.valid = s.inliers >= 0.15 * static_cast<double>(pts.size()) && s.behind < s.inliers;
  return plane;
}

CrossingMap FindCrossingSurfaces(const DepthImage& depth, const SupportPlane& plane,
                                 const PixelRect& rect, const SegmentationParams& params) {
  CrossingMap map;
  if (!plane.valid || depth.empty()) return map;
  const Window win = Grown(rect, 1.0, 1.0, depth.width(), depth.height());
  const int u0 = win.u0, v0 = win.v0;
  map.stride = StrideFor(win, 300000.0);
  map.window = {u0, v0, (win.u1 - u0 + map.stride - 1) / map.stride,
                (win.v1 - v0 + map.stride - 1) / map.stride};
  const int w = map.window.width, h = map.window.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<float> z(n, 0.0f);
  std::vector<int32_t> parent(n, -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int u = u0 + x * map.stride, v = v0 + y * map.stride;
      const float d = depth.at(u, v);
      const double zp = plane.DepthAt(u, v);
      if (!(d > 0.0f) || zp <= 0.0 || zp - d < 2.0 * Tolerance(d)) continue;  // not above
      const size_t i = static_cast<size_t>(y) * w + x;
      z[i] = d;
      parent[i] = static_cast<int32_t>(i);
    }
  }
  if (params.crease_sigmas > 0.0) RemoveCreases(depth, map, params.crease_sigmas, &parent);
  constexpr int kDx[4] = {1, -1, 0, 1}, kDy[4] = {0, 1, 1, 1};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (parent[i] < 0) continue;
      const float tol = static_cast<float>(std::max(0.01, 4.0 * DepthSigma(z[i])) * map.stride);
      for (int k = 0; k < 4; ++k) {
        const int qx = x + kDx[k], qy = y + kDy[k];
        if (qx < 0 || qx >= w || qy >= h) continue;
        const size_t j = static_cast<size_t>(qy) * w + qx;
        if (parent[j] >= 0 && std::fabs(z[j] - z[i]) <= tol)
          JoinSets(parent, static_cast<int32_t>(i), static_cast<int32_t>(j));
      }
    }
  }
  // Pixels of each surface inside and outside the rectangle.
  std::vector<int> inside(n, 0), outside(n, 0);
  for (int y = 0; y < h; ++y) {
    const int v = v0 + y * map.stride;
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (parent[i] < 0) continue;
      const int u = u0 + x * map.stride;
      const bool in =
          u >= rect.x && v >= rect.y && u < rect.x + rect.width && v < rect.y + rect.height;
      ++(in ? inside : outside)[FindRoot(parent, static_cast<int32_t>(i))];
    }
  }
  // Without the crease split a box standing on a bigger one joins it in depth, so the surface
  // with most pixels inside the rectangle is spared: taken to be what the operator boxed.
  int spared = -1;
  for (size_t i = 0; params.crease_sigmas <= 0.0 && i < n; ++i) {
    if (parent[i] == static_cast<int>(i) && (spared < 0 || inside[i] > inside[spared]))
      spared = static_cast<int>(i);
  }
  map.crossing.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (parent[i] < 0) continue;
    const int root = FindRoot(parent, static_cast<int32_t>(i));
    map.crossing[i] =
        root != spared && outside[root] > params.crossing_outside_fraction * inside[root] ? 1 : 0;
  }
  return map;
}

void ComputeDepthCues(const SupportPlane& plane, const CrossingMap& crossing,
                      const SegmentationParams& params, GraphLevel* level) {
  const size_t n = level->size();
  level->depth_weight.assign(level->use_range ? n : 0, 0.0f);
  level->support_fg.assign(level->use_range ? n : 0, 0.0f);
  level->support_bg.assign(level->use_range ? n : 0, 0.0f);
  if (!level->use_range) return;
  const bool prior =
      plane.valid && (params.support_weight > 0.0 || params.above_support_weight > 0.0);
  std::array<float, 9> nb{};
  for (int y = 0; y < level->height; ++y) {
    for (int x = 0; x < level->width; ++x) {
      const size_t i = static_cast<size_t>(y) * level->width + x;
      const float z = level->depth_m[i];
      if (!(z > 0.0f)) continue;
      const double sigma = DepthSigma(z);
      float r = 1.0f;
      if (params.depth_reliability) {
        int k = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= level->width || qy >= level->height) continue;
            const float q = level->depth_m[static_cast<size_t>(qy) * level->width + qx];
            if (q > 0.0f) nb[k++] = q;
          }
        }
        std::nth_element(nb.begin(), nb.begin() + k / 2, nb.begin() + k);
        const double dev = (z - nb[k / 2]) / (3.0 * sigma * level->scale);
        r = static_cast<float>(std::exp(-0.5 * dev * dev));
        if (k < 5) r *= 0.5f;  // at the edge of a hole: depth there is often a mixed pixel
      }
      level->depth_weight[i] = r;
      if (!prior) continue;
      const double u = level->x0 + (x + 0.5) * level->scale - 0.5;
      const double v = level->y0 + (y + 0.5) * level->scale - 0.5;
      const double zp = plane.DepthAt(u, v);
      if (zp <= 0.0) continue;
      const double h = zp - z, tol = Tolerance(z);  // h > 0: in front of (above) the support
      const double t = std::clamp((h - tol) / tol, 0.0, 1.0);
      level->support_fg[i] = static_cast<float>(params.support_weight * r * (1.0 - t));
      level->support_bg[i] = static_cast<float>(params.above_support_weight * r * t);
      if (params.crossing_weight > 0.0 && crossing.At(u, v)) {
        level->support_bg[i] = 0.0f;
        level->support_fg[i] += static_cast<float>(params.crossing_weight * r);
      }
    }
  }
}

void StartWithoutSupport(GraphLevel* level) {
  if (level->support_fg.empty()) return;
  const auto on_support = [&](size_t i) { return level->support_fg[i] > level->support_bg[i]; };
  size_t soft = 0, above = 0;
  for (size_t i = 0; i < level->size(); ++i) {
    if (level->hard[i] != kSoft || !level->fg[i]) continue;
    ++soft;
    above += !on_support(i);
  }
  if (above < soft / 20) return;  // (nearly) all on the support: a flat object
  for (size_t i = 0; i < level->size(); ++i) {
    if (level->hard[i] == kSoft && on_support(i)) level->fg[i] = 0;
  }
}

}  // namespace tandem::perception::internal

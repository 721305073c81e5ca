// Facet detection steps (paper 001, 4.1) on FacetImages' buffers: points, depth edges, PCA
// window normals, normal images, downscaled mean shift and connected regions.
#include "perception/internal_facet_steps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "perception/internal_union_find.h"

namespace tandem::perception::internal {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Sums of one window: n, x, y, z, xx, xy, xz, yy, yz, zz.
constexpr int kSums = 10;

inline void AddPoint(double* s, double sign, float xf, float yf, float zf) {
  const double x = xf, y = yf, z = zf;
  s[0] += sign;
  s[1] += sign * x;
  s[2] += sign * y;
  s[3] += sign * z;
  s[4] += sign * x * x;
  s[5] += sign * x * y;
  s[6] += sign * x * z;
  s[7] += sign * y * y;
  s[8] += sign * y * z;
  s[9] += sign * z * z;
}

// The unit eigenvector of the smallest eigenvalue of the symmetric positive semi-definite
// c, or false if c's two smaller eigenvalues are both (nearly) zero (collinear points).
// Newton on the characteristic polynomial from 0 reaches the smallest root from below
// without overshoot (the polynomial is convex and decreasing there); the eigenvector is
// the longest cross product of two rows of c - lambda I. About 2.5x faster than Eigen's
// computeDirect, which finds all three pairs with trigonometry.
bool SmallestEigenvector(const Eigen::Matrix3d& c, Eigen::Vector3d* out) {
  const double a = c(0, 0), b = c(0, 1), cc = c(0, 2), d = c(1, 1), e = c(1, 2), f = c(2, 2);
  const double tr = a + d + f;
  if (!(tr > 0)) return false;
  const double c2 = a * d + a * f + d * f - b * b - cc * cc - e * e;
  const double det = a * (d * f - e * e) - b * (b * f - e * cc) + cc * (b * e - d * cc);
  double l = 0;
  for (int it = 0; it < 16; ++it) {
    const double p = ((-l + tr) * l - c2) * l + det;
    const double dp = (-3 * l + 2 * tr) * l - c2;
    if (!(dp < 0)) break;
    const double step = p / dp;
    l -= step;
    if (std::fabs(step) <= 1e-10 * tr) break;  // far below the eigenvalue gaps
  }
  // The two other eigenvalues: roots of x^2 - (tr - l) x + (c2 - l (tr - l)).
  const double sum = tr - l, prod = c2 - l * sum;
  const double disc = std::max(0.0, sum * sum - 4 * prod);
  const double mid = 0.5 * (sum - std::sqrt(disc)), big = 0.5 * (sum + std::sqrt(disc));
  if (!(mid > 1e-9 * big)) return false;
  const Eigen::Vector3d r0(a - l, b, cc), r1(b, d - l, e), r2(cc, e, f - l);
  const Eigen::Vector3d v[3] = {r0.cross(r1), r0.cross(r2), r1.cross(r2)};
  const double n[3] = {v[0].squaredNorm(), v[1].squaredNorm(), v[2].squaredNorm()};
  const int k = n[0] >= n[1] ? (n[0] >= n[2] ? 0 : 2) : (n[1] >= n[2] ? 1 : 2);
  if (!(n[k] > 0)) return false;
  *out = v[k] / std::sqrt(n[k]);
  return true;
}

// Unit normal of the sums' plane fit toward the camera (origin), or false when the window
// has fewer than min_n points or they are (nearly) collinear. Sums may be relative to an
// offset o (the point coordinates minus o); `center` is the window's center point.
bool NormalFromSums(const double* s, int min_n, const Eigen::Vector3d& center, float* out) {
  const double n = s[0];
  if (n < min_n) return false;
  const double inv = 1.0 / n;
  const double mx = s[1] * inv, my = s[2] * inv, mz = s[3] * inv;
  Eigen::Matrix3d c;
  c(0, 0) = s[4] * inv - mx * mx;
  c(0, 1) = c(1, 0) = s[5] * inv - mx * my;
  c(0, 2) = c(2, 0) = s[6] * inv - mx * mz;
  c(1, 1) = s[7] * inv - my * my;
  c(1, 2) = c(2, 1) = s[8] * inv - my * mz;
  c(2, 2) = s[9] * inv - mz * mz;
  Eigen::Vector3d normal;
  if (!SmallestEigenvector(c, &normal)) return false;
  if (normal.dot(center) > 0) normal = -normal;
  out[0] = static_cast<float>(normal.x());
  out[1] = static_cast<float>(normal.y());
  out[2] = static_cast<float>(normal.z());
  return true;
}

// Window minimum / maximum of z (valid points only) into z_lo / z_hi: separable, a row pass
// into line_lo / line_hi (through one padded row, +-inf where there is no point), then a
// column pass row by row; both inner loops run along rows so that they vectorize.
void WindowZRange(int r, FacetScratch& s) {
  const Image<float>& p = s.points_C;
  const int w = p.width(), h = p.height();
  s.z_lo.ResizeNoFill(w, h, 1);
  s.z_hi.ResizeNoFill(w, h, 1);
  s.line_lo.resize(static_cast<size_t>(w) * h + 2 * (w + 2 * r));
  s.line_hi.resize(s.line_lo.size());
  float* pad_lo = s.line_lo.data() + static_cast<size_t>(w) * h;
  float* pad_hi = s.line_hi.data() + static_cast<size_t>(w) * h;
  for (int v = 0; v < h; ++v) {
    const float* row = &p.at(0, v, 0);
    std::fill(pad_lo, pad_lo + w + 2 * r, kInf);
    std::fill(pad_hi, pad_hi + w + 2 * r, -kInf);
    for (int u = 0; u < w; ++u) {
      const float z = row[3 * u + 2];
      if (z > 0) pad_lo[u + r] = pad_hi[u + r] = z;
    }
    float* lo = s.line_lo.data() + static_cast<size_t>(v) * w;
    float* hi = s.line_hi.data() + static_cast<size_t>(v) * w;
    std::copy(pad_lo, pad_lo + w, lo);
    std::copy(pad_hi, pad_hi + w, hi);
    for (int k = 1; k <= 2 * r; ++k) {
      for (int u = 0; u < w; ++u) {
        lo[u] = std::min(lo[u], pad_lo[u + k]);
        hi[u] = std::max(hi[u], pad_hi[u + k]);
      }
    }
  }
  for (int v = 0; v < h; ++v) {
    float* lo = &s.z_lo.at(0, v);
    float* hi = &s.z_hi.at(0, v);
    std::fill(lo, lo + w, kInf);
    std::fill(hi, hi + w, -kInf);
    for (int j = std::max(0, v - r); j <= std::min(h - 1, v + r); ++j) {
      const float* a = s.line_lo.data() + static_cast<size_t>(j) * w;
      const float* b = s.line_hi.data() + static_cast<size_t>(j) * w;
      for (int u = 0; u < w; ++u) {
        lo[u] = std::min(lo[u], a[u]);
        hi[u] = std::max(hi[u], b[u]);
      }
    }
  }
}

// The plane fit of one window point by point, leaving out points farther than max_dz in z
// from the center: the path for windows across a discontinuity. Sums are taken relative to
// the center for accuracy.
bool DirectNormal(const Image<float>& p, int u, int v, int r, float max_dz, int min_n, float* out) {
  const int w = p.width(), h = p.height();
  const float cx = p.at(u, v, 0), cy = p.at(u, v, 1), cz = p.at(u, v, 2);
  double s[kSums] = {0};
  for (int j = std::max(0, v - r); j <= std::min(h - 1, v + r); ++j) {
    const float* row = &p.at(0, j, 0);
    for (int i = std::max(0, u - r); i <= std::min(w - 1, u + r); ++i) {
      const float z = row[3 * i + 2];
      if (z > 0 && std::fabs(z - cz) <= max_dz)
        AddPoint(s, 1.0, row[3 * i] - cx, row[3 * i + 1] - cy, z - cz);
    }
  }
  return NormalFromSums(s, min_n, Eigen::Vector3d(cx, cy, cz), out);
}

}  // namespace

void ComputePoints(const DepthImage& depth_m, const CameraIntrinsics& k, FacetScratch& s) {
  const int w = depth_m.width(), h = depth_m.height();
  s.points_C.ResizeNoFill(w, h, 3);
  const float ifx = static_cast<float>(1.0 / k.fx_px), ify = static_cast<float>(1.0 / k.fy_px);
  const float cx = static_cast<float>(k.cx_px), cy = static_cast<float>(k.cy_px);
  for (int v = 0; v < h; ++v) {
    const float* d = &depth_m.at(0, v);
    float* out = &s.points_C.at(0, v, 0);
    const float yf = (static_cast<float>(v) - cy) * ify;
    for (int u = 0; u < w; ++u) {
      const float z = d[u] > 0 && std::isfinite(d[u]) ? d[u] : 0.0f;
      out[3 * u] = (static_cast<float>(u) - cx) * ifx * z;
      out[3 * u + 1] = yf * z;
      out[3 * u + 2] = z;
    }
  }
}

void ComputeDepthEdges(const DepthImage& depth_m, double depth_jump_m, ImageRgb8& edges) {
  const int w = depth_m.width(), h = depth_m.height();
  edges.ResizeNoFill(w, h, 1);
  // 1 um of slack: a step stored in float as 1.02 - 1.00 must count as 2 cm.
  const float jump = static_cast<float>(depth_jump_m - 1e-6);
  for (int v = 0; v < h; ++v) {
    const float* rows[3] = {v > 0 ? &depth_m.at(0, v - 1) : nullptr, &depth_m.at(0, v),
                            v + 1 < h ? &depth_m.at(0, v + 1) : nullptr};
    uint8_t* out = &edges.at(0, v);
    for (int u = 0; u < w; ++u) {
      const float z = rows[1][u];
      bool edge = !(z > 0) || !std::isfinite(z);
      for (int j = 0; j < 3 && !edge; ++j) {
        if (!rows[j]) continue;
        for (int i = std::max(0, u - 1); i <= std::min(w - 1, u + 1); ++i) {
          const float zn = rows[j][i];
          if (!(zn > 0) || !(std::fabs(zn - z) < jump)) {
            edge = true;
            break;
          }
        }
      }
      out[u] = edge ? 255 : 0;
    }
  }
}

void ComputePcaNormals(int r, double max_depth_diff_m, FacetScratch& s) {
  const Image<float>& p = s.points_C;
  const int w = p.width(), h = p.height();
  const int min_n = std::max(3, (2 * r + 1) * (2 * r + 1) / 4);
  const float max_dz = static_cast<float>(max_depth_diff_m);
  s.normals_C.ResizeNoFill(w, h, 3);
  WindowZRange(r, s);
  // Running sums: column sums over rows [v - r, v + r], then a sliding sum along the row.
  std::vector<double>& cs = s.column_sums;
  cs.assign(static_cast<size_t>(w) * kSums, 0.0);
  auto add_row = [&](int row, double sign) {
    const float* pr = &p.at(0, row, 0);
    for (int u = 0; u < w; ++u) {
      if (pr[3 * u + 2] > 0)
        AddPoint(&cs[static_cast<size_t>(u) * kSums], sign, pr[3 * u], pr[3 * u + 1],
                 pr[3 * u + 2]);
    }
  };
  for (int row = 0; row <= std::min(r, h - 1); ++row) add_row(row, 1.0);
  for (int v = 0; v < h; ++v) {
    if (v > 0) {
      if (v + r < h) add_row(v + r, 1.0);
      if (v - r - 1 >= 0) add_row(v - r - 1, -1.0);
    }
    double box[kSums] = {0};
    for (int u = 0; u <= std::min(r, w - 1); ++u)
      for (int k = 0; k < kSums; ++k) box[k] += cs[static_cast<size_t>(u) * kSums + k];
    const float* pr = &p.at(0, v, 0);
    float* nr = &s.normals_C.at(0, v, 0);
    const float* lo = &s.z_lo.at(0, v);
    const float* hi = &s.z_hi.at(0, v);
    for (int u = 0; u < w; ++u) {
      if (u > 0) {
        if (u + r < w)
          for (int k = 0; k < kSums; ++k) box[k] += cs[static_cast<size_t>(u + r) * kSums + k];
        if (u - r - 1 >= 0)
          for (int k = 0; k < kSums; ++k) box[k] -= cs[static_cast<size_t>(u - r - 1) * kSums + k];
      }
      float* out = nr + 3 * u;
      const float zc = pr[3 * u + 2];
      bool ok = false;
      if (zc > 0) {
        if (hi[u] - zc <= max_dz && zc - lo[u] <= max_dz) {
          ok = NormalFromSums(box, min_n, Eigen::Vector3d(pr[3 * u], pr[3 * u + 1], zc), out);
        } else {
          ok = DirectNormal(p, u, v, r, max_dz, min_n, out);
        }
      }
      if (!ok) out[0] = out[1] = out[2] = 0.0f;
    }
  }
}

void ComputeNormalImages(const FacetScratch& s, const ImageRgb8& edges, ImageRgb8& normals_rgb,
                         ImageRgb8& overlay) {
  const int w = s.normals_C.width(), h = s.normals_C.height();
  normals_rgb.ResizeNoFill(w, h, 3);
  overlay.ResizeNoFill(w, h, 3);
  const size_t n = static_cast<size_t>(w) * h;
  const float* nc = s.normals_C.data();
  const uint8_t* e = edges.data();
  uint8_t* rgb = normals_rgb.data();
  uint8_t* ov = overlay.data();
  for (size_t i = 0; i < n; ++i) {
    const float* nn = nc + 3 * i;
    const bool none = nn[0] == 0.0f && nn[1] == 0.0f && nn[2] == 0.0f;
    for (int c = 0; c < 3; ++c) {
      const uint8_t value =
          none ? 0 : static_cast<uint8_t>(std::clamp((nn[c] + 1.0f) * 127.5f + 0.5f, 0.0f, 255.0f));
      rgb[3 * i + c] = value;
      ov[3 * i + c] = e[i] ? 0 : value;
    }
  }
}

void MeanShift(const FacetParams& params, FacetImages& images) {
  FacetScratch& s = images.scratch;
  const ImageRgb8& ov = images.overlay;
  const int w = ov.width(), h = ov.height(), f = params.mean_shift_downscale;
  const int ws = (w + f - 1) / f, hs = (h + f - 1) / f;
  s.small_overlay.ResizeNoFill(ws, hs, 3);
  s.small_edges.ResizeNoFill(ws, hs, 1);
  s.small_filtered.ResizeNoFill(ws, hs, 3);
  const float* nc = s.normals_C.data();
  // A shrunk pixel touching any edge stays an edge, so that thin discontinuity lines keep
  // separating regions after shrinking (an area average would gray them out).
  for (int vs = 0; vs < hs; ++vs) {
    for (int us = 0; us < ws; ++us) {
      bool edge = false;
      int sum[3] = {0, 0, 0}, count = 0;
      for (int v = vs * f; v < std::min(h, vs * f + f) && !edge; ++v) {
        for (int u = us * f; u < std::min(w, us * f + f); ++u) {
          const size_t i = static_cast<size_t>(v) * w + u;
          if (images.depth_edges.data()[i] || nc[3 * i + 2] == 0.0f) {
            edge = true;
            break;
          }
          for (int c = 0; c < 3; ++c) sum[c] += ov.data()[3 * i + c];
          ++count;
        }
      }
      s.small_edges.at(us, vs) = edge ? 1 : 0;
      for (int c = 0; c < 3; ++c)
        s.small_overlay.at(us, vs, c) =
            edge ? 0 : static_cast<uint8_t>((sum[c] + count / 2) / count);
    }
  }
  cv::Mat src(hs, ws, CV_8UC3, s.small_overlay.data());
  cv::Mat dst(hs, ws, CV_8UC3, s.small_filtered.data());
  cv::pyrMeanShiftFiltering(
      src, dst, params.mean_shift_spatial_px, params.mean_shift_color, 0,
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 5, 1));
  TANDEM_DEMAND(dst.data == s.small_filtered.data());
  images.mean_shift.ResizeNoFill(w, h, 3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      for (int c = 0; c < 3; ++c)
        images.mean_shift.at(u, v, c) = s.small_filtered.at(u / f, v / f, c);
    }
  }
}

namespace {

// Union-find of 4-neighbouring non-edge shrunk pixels whose filtered colors agree.
void JoinSmallRegions(const FacetScratch& s, int tolerance, std::vector<int32_t>& parent) {
  const int ws = s.small_filtered.width(), hs = s.small_filtered.height();
  parent.resize(static_cast<size_t>(ws) * hs);
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int32_t>(i);
  const uint8_t* e = s.small_edges.data();
  const uint8_t* c = s.small_filtered.data();
  auto similar = [&](int32_t a, int32_t b) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(c[3 * a + k] - c[3 * b + k]) > tolerance) return false;
    return true;
  };
  for (int v = 0; v < hs; ++v) {
    for (int u = 0; u < ws; ++u) {
      const int32_t i = v * ws + u;
      if (e[i]) continue;
      if (u + 1 < ws && !e[i + 1] && similar(i, i + 1)) JoinSets(parent, i, i + 1);
      if (v + 1 < hs && !e[i + ws] && similar(i, i + ws)) JoinSets(parent, i, i + ws);
    }
  }
}

// Flattens the union-find (parent[i] = root) and sets region_label[root] = 1 for the regions
// with a core: a shrunk pixel whose 3x3 neighbourhood (clipped at the image border) is all in
// the region. Regions without one are bands a few pixels thick, mostly where the normal
// window straddles a crease (the top and front of a box): their pixels go to the neighbouring
// regions when growing back instead of becoming facets of their own.
void MarkCores(FacetScratch& s) {
  const int ws = s.small_edges.width(), hs = s.small_edges.height();
  std::vector<int32_t>& root = s.parent;
  for (size_t i = 0; i < root.size(); ++i) root[i] = root[root[i]];  // roots precede members
  std::vector<int32_t>& has_core = s.region_label;
  has_core.assign(root.size(), 0);
  const uint8_t* e = s.small_edges.data();
  for (int v = 0; v < hs; ++v) {
    for (int u = 0; u < ws; ++u) {
      const int32_t i = v * ws + u;
      if (e[i] || has_core[root[i]]) continue;
      bool core = true;
      for (int j = std::max(0, v - 1); j <= std::min(hs - 1, v + 1) && core; ++j)
        for (int k = std::max(0, u - 1); k <= std::min(ws - 1, u + 1) && core; ++k)
          core = !e[j * ws + k] && root[j * ws + k] == root[i];
      if (core) has_core[root[i]] = 1;
    }
  }
}

// Full-resolution region ids: the shrunk pixel's region for eligible pixels (no edge, a
// normal) whose shrunk pixel is no edge and in a region with a core, then grown
// breadth-first through eligible pixels from the labelled ones; -1 where no region reaches.
void GrowToFullResolution(const FacetImages& images, int f, FacetScratch& s) {
  const int w = images.depth_edges.width(), h = images.depth_edges.height();
  const int ws = s.small_edges.width();
  constexpr int32_t kNone = -1, kPending = -2;
  s.full_regions.ResizeNoFill(w, h, 1);
  int32_t* fr = s.full_regions.data();
  const uint8_t* e = images.depth_edges.data();
  const float* nc = s.normals_C.data();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (e[i] || nc[3 * i + 2] == 0.0f) {
        fr[i] = kNone;
        continue;
      }
      const int32_t si = (v / f) * ws + u / f;
      const int32_t root = s.parent[si];
      fr[i] = s.small_edges.data()[si] || !s.region_label[root] ? kPending : root;
    }
  }
  std::vector<int32_t>& queue = s.queue;
  queue.clear();
  auto pending_next_to = [&](int32_t i) {
    const int u = i % w, v = i / w;
    return (u > 0 && fr[i - 1] == kPending) || (u + 1 < w && fr[i + 1] == kPending) ||
           (v > 0 && fr[i - w] == kPending) || (v + 1 < h && fr[i + w] == kPending);
  };
  for (int32_t i = 0; i < w * h; ++i)
    if (fr[i] >= 0 && pending_next_to(i)) queue.push_back(i);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int32_t i = queue[head];
    const int u = i % w, v = i / w;
    const int32_t nbrs[4] = {u > 0 ? i - 1 : -1, u + 1 < w ? i + 1 : -1, v > 0 ? i - w : -1,
                             v + 1 < h ? i + w : -1};
    for (int32_t j : nbrs) {
      if (j >= 0 && fr[j] == kPending) {
        fr[j] = fr[i];
        queue.push_back(j);
      }
    }
  }
  for (int32_t i = 0; i < w * h; ++i)
    if (fr[i] == kPending) fr[i] = kNone;
}

}  // namespace

int ExtractRegions(const FacetParams& params, FacetImages& images) {
  FacetScratch& s = images.scratch;
  const int f = params.mean_shift_downscale;
  JoinSmallRegions(s, static_cast<int>(std::floor(params.region_color_tolerance)), s.parent);
  MarkCores(s);
  GrowToFullResolution(images, f, s);
  const int w = images.depth_edges.width(), h = images.depth_edges.height();
  const size_t n_small = s.parent.size();
  s.region_size.assign(n_small, 0);
  const int32_t* fr = s.full_regions.data();
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
    if (fr[i] >= 0) ++s.region_size[fr[i]];
  s.region_order.clear();
  for (size_t r = 0; r < n_small; ++r)
    if (s.region_size[r] >= params.min_facet_px) s.region_order.push_back(static_cast<int32_t>(r));
  // Largest first; ties by region id (the region's first shrunk pixel), so labels are
  // deterministic.
  std::sort(s.region_order.begin(), s.region_order.end(), [&](int32_t a, int32_t b) {
    return s.region_size[a] != s.region_size[b] ? s.region_size[a] > s.region_size[b] : a < b;
  });
  if (static_cast<int>(s.region_order.size()) > params.max_facets)
    s.region_order.resize(params.max_facets);
  s.region_label.assign(n_small, 0);
  for (size_t k = 0; k < s.region_order.size(); ++k)
    s.region_label[s.region_order[k]] = static_cast<int32_t>(k + 1);
  images.labels.ResizeNoFill(w, h, 1);
  uint16_t* labels = images.labels.data();
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
    labels[i] = fr[i] >= 0 ? static_cast<uint16_t>(s.region_label[fr[i]]) : 0;
  return static_cast<int>(s.region_order.size());
}

}  // namespace tandem::perception::internal

// Facet detection and actionable information (paper 001, sections 4.1 and 4.2).
#include "perception/facets.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/stopwatch.h"
#include "perception/internal_facet_steps.h"

namespace tandem::perception {
namespace {

using Clock = std::chrono::steady_clock;

template <typename T>
void RequireRange(const char* field, T value, T lo, T hi, const char* what) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream os;
    os << "FacetParams." << field << " = " << value << ": must be " << what;
    throw std::invalid_argument(os.str());
  }
}

void RequireFrame(const char* what, int width, int height, int channels,
                  const CameraIntrinsics& intrinsics) {
  if (width != intrinsics.width || height != intrinsics.height || channels != 1) {
    std::ostringstream os;
    os << what << ": " << width << "x" << height << "x" << channels
       << " does not match the intrinsics' " << intrinsics.width << "x" << intrinsics.height
       << " (1 channel)";
    throw std::invalid_argument(os.str());
  }
}

std::string Cm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f cm", m * 100.0);
  return buf;
}

// The lowest point of the frame in W as a horizontal plane: the support when nothing better
// is known.
SupportSurface LowestPointPlane(const Image<float>& points_C, const Eigen::Isometry3d& X_WC) {
  double z_min = std::numeric_limits<double>::infinity();
  const size_t n = static_cast<size_t>(points_C.width()) * points_C.height();
  const float* p = points_C.data();
  for (size_t i = 0; i < n; ++i) {
    if (p[3 * i + 2] > 0)
      z_min = std::min(z_min, (X_WC * Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2])).z());
  }
  SupportSurface plane;
  plane.n_W = Eigen::Vector3d::UnitZ();
  plane.d = std::isfinite(z_min) ? -z_min : 0.0;
  plane.source = "none";
  return plane;
}

// Per facet: pixel statistics, points in W and the summed cross-product normal (camera
// frame) of its 2x2 cells.
void GatherFacetPixels(const LabelImage& labels, const DepthImage& depth_m,
                       const CameraIntrinsics& k, const Eigen::Isometry3d& X_WC,
                       std::vector<Facet>& facets, std::vector<Eigen::Vector3d>& normal_sums) {
  const int w = labels.width(), h = labels.height();
  std::vector<int> valid(facets.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int id = labels.at(u, v);
      if (id == 0) continue;
      Facet& f = facets[id - 1];
      if (f.pixel_count == 0) {
        f.u_min = f.u_max = u;
        f.v_min = f.v_max = v;
      }
      ++f.pixel_count;
      f.u_min = std::min(f.u_min, u);
      f.u_max = std::max(f.u_max, u);
      f.v_min = std::min(f.v_min, v);
      f.v_max = std::max(f.v_max, v);
      f.centroid_px += Eigen::Vector2d(u, v);
      if (depth_m.at(u, v) > 0) ++valid[id - 1];
    }
  }
  for (size_t i = 0; i < facets.size(); ++i) facets[i].points_W.reserve(valid[i]);
  const Eigen::Isometry3f X_WCf = X_WC.cast<float>();
  const float ifx = static_cast<float>(1.0 / k.fx_px), ify = static_cast<float>(1.0 / k.fy_px);
  const float cx = static_cast<float>(k.cx_px), cy = static_cast<float>(k.cy_px);
  auto point_C = [&](int u, int v) {
    const float z = depth_m.at(u, v);
    return Eigen::Vector3f((static_cast<float>(u) - cx) * ifx * z,
                           (static_cast<float>(v) - cy) * ify * z, z);
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int id = labels.at(u, v);
      if (id == 0 || !(depth_m.at(u, v) > 0)) continue;
      const Eigen::Vector3f p = point_C(u, v);
      facets[id - 1].points_W.push_back(X_WCf * p);
      if (u + 1 < w && v + 1 < h && labels.at(u + 1, v) == id && labels.at(u, v + 1) == id &&
          depth_m.at(u + 1, v) > 0 && depth_m.at(u, v + 1) > 0) {
        // (down - p) x (right - p) points toward the camera for a surface facing it.
        normal_sums[id - 1] += (point_C(u, v + 1) - p).cross(point_C(u + 1, v) - p).cast<double>();
      }
    }
  }
  for (Facet& f : facets)
    if (f.pixel_count > 0) f.centroid_px /= f.pixel_count;
}

// COG, PCA axes, extents, normal, heights, grasp width and support test of one facet.
void AnalyzeOne(const Eigen::Isometry3d& X_WC, const SupportSurface& support,
                const FacetAnalysisParams& params, const Eigen::Vector3d& normal_sum_C,
                std::vector<double>& heights, Facet& f) {
  const size_t n = f.points_W.size();
  if (n == 0) return;
  Eigen::Vector3d cog = Eigen::Vector3d::Zero();
  for (const auto& p : f.points_W) cog += p.cast<double>();
  cog /= static_cast<double>(n);
  f.cog_W = cog;
  const Eigen::Vector3d eye_W = X_WC.translation();
  heights.clear();
  for (const auto& p : f.points_W) heights.push_back(support.Height(p.cast<double>()));
  f.cog_height_m = support.Height(cog);
  f.top_height_m = *std::max_element(heights.begin(), heights.end());
  // Within the distance on either side: a floor seen below the table is not the support.
  for (double& z : heights) z = std::fabs(z);
  const size_t k90 = std::min(n - 1, static_cast<size_t>(std::floor(0.9 * (n - 1))));
  std::nth_element(heights.begin(), heights.begin() + k90, heights.end());
  f.is_support = heights[k90] < params.support_distance_m;

  Eigen::Vector3d normal = X_WC.linear() * normal_sum_C;
  if (normal.norm() > 0) {
    normal.normalize();
    if (normal.dot(eye_W - cog) < 0) normal = -normal;
  }
  if (static_cast<int>(n) < params.min_points) {
    if (normal.norm() > 0) f.normal_W = normal;
    return;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : f.points_W) {
    const Eigen::Vector3d d = p.cast<double>() - cog;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d e1 = es.eigenvectors().col(2), e3 = es.eigenvectors().col(0);
  if (e3.dot(eye_W - cog) < 0) e3 = -e3;
  // Principal axis toward the image's right (else down), so that its sign is reproducible.
  const Eigen::Vector3d right_W = X_WC.linear().col(0), down_W = X_WC.linear().col(1);
  const double along = std::fabs(e1.dot(right_W)) > 1e-6 ? e1.dot(right_W) : e1.dot(down_W);
  if (along < 0) e1 = -e1;
  const Eigen::Vector3d e2 = e3.cross(e1);
  f.axes_W.col(0) = e1;
  f.axes_W.col(1) = e2;
  f.axes_W.col(2) = e3;
  f.normal_W = normal.norm() > 0 ? normal : e3;

  // Extents along the axes, and the width across the grasp in the support plane.
  const Eigen::Vector3d& up = support.n_W;
  Eigen::Vector3d along_plane = e1 - e1.dot(up) * up;
  if (along_plane.norm() < 0.2) along_plane = e2 - e2.dot(up) * up;
  along_plane.normalize();
  const Eigen::Vector3d across = up.cross(along_plane);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double across_lo = lo.x(), across_hi = hi.x();
  for (const auto& p : f.points_W) {
    const Eigen::Vector3d d = p.cast<double>() - cog;
    const Eigen::Vector3d q = f.axes_W.transpose() * d;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    const double a = across.dot(d);
    across_lo = std::min(across_lo, a);
    across_hi = std::max(across_hi, a);
  }
  f.extent_m = hi - lo;
  f.grasp_width_m = across_hi - across_lo;
}

}  // namespace

void FacetParams::Validate() const {
  RequireRange("depth_jump_m", depth_jump_m, 1e-4, 10.0, "in [0.0001, 10] m");
  RequireRange("normal_radius_px", normal_radius_px, 1, 32, "in [1, 32] px");
  RequireRange("normal_max_depth_diff_m", normal_max_depth_diff_m, 1e-4, 10.0, "in [0.0001, 10] m");
  if (mean_shift_downscale != 1 && mean_shift_downscale != 2 && mean_shift_downscale != 4) {
    throw std::invalid_argument("FacetParams.mean_shift_downscale = " +
                                std::to_string(mean_shift_downscale) + ": must be 1, 2 or 4");
  }
  RequireRange("mean_shift_spatial_px", mean_shift_spatial_px, 1.0, 100.0, "in [1, 100] px");
  RequireRange("mean_shift_color", mean_shift_color, 1.0, 442.0, "in [1, 442]");
  RequireRange("region_color_tolerance", region_color_tolerance, 0.0, 255.0, "in [0, 255]");
  RequireRange("min_facet_px", min_facet_px, 1, 1 << 30, "at least 1 px");
  RequireRange("max_facets", max_facets, 1, 65535, "in [1, 65535]");
}

SupportSurface SupportFromPoints(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                 const Eigen::Vector3d& c_W, const Eigen::Vector3d& up_W) {
  const Eigen::Vector3d ab = b_W - a_W, ac = c_W - a_W, bc = c_W - b_W;
  const double shortest = std::min({ab.norm(), ac.norm(), bc.norm()});
  // The smallest angle of the triangle: sin = 2 area / (product of its two longer sides).
  const Eigen::Vector3d n = ab.cross(ac);
  const double sides[3] = {ab.norm(), ac.norm(), bc.norm()};
  const double longest = std::max({sides[0], sides[1], sides[2]});
  const double middle = sides[0] + sides[1] + sides[2] - longest - shortest;
  const double sin_min = shortest < 1e-3 ? 0.0 : n.norm() / (longest * middle);
  if (!std::isfinite(sin_min) || sin_min < std::sin(0.5 * M_PI / 180.0)) {
    std::ostringstream os;
    os << "support points (" << a_W.transpose() << "), (" << b_W.transpose() << "), ("
       << c_W.transpose() << ") are collinear or coincide: mark three points that span the "
       << "surface";
    throw std::invalid_argument(os.str());
  }
  SupportSurface plane;
  plane.n_W = n.normalized();
  if (plane.n_W.dot(up_W) < 0) plane.n_W = -plane.n_W;
  plane.d = -plane.n_W.dot(a_W);
  plane.source = "operator";
  return plane;
}

std::optional<SupportSurface> FitSupportPlane(const OrganizedCloud& cloud_C,
                                              const Eigen::Isometry3d& X_WC, double distance_m,
                                              int min_inliers) {
  if (static_cast<size_t>(cloud_C.width) * cloud_C.height != cloud_C.points.size())
    throw std::invalid_argument("cloud_C: " + std::to_string(cloud_C.points.size()) +
                                " points for " + std::to_string(cloud_C.width) + "x" +
                                std::to_string(cloud_C.height));
  if (!(distance_m > 0)) throw std::invalid_argument("distance_m must be > 0");
  Image<float> points(cloud_C.width, cloud_C.height, 3);
  for (int v = 0; v < cloud_C.height; ++v) {
    for (int u = 0; u < cloud_C.width; ++u) {
      const PointXyzRgb& p = cloud_C.at(u, v);
      if (!p.valid() || !(p.z > 0)) continue;
      points.at(u, v, 0) = p.x;
      points.at(u, v, 1) = p.y;
      points.at(u, v, 2) = p.z;
    }
  }
  return internal::FitPlaneRansac(points, X_WC, distance_m, min_inliers);
}

FacetSet DetectFacets(const DepthImage& depth_m, const CameraIntrinsics& intrinsics,
                      const Eigen::Isometry3d& X_WC, const FacetParams& params, FacetImages& images,
                      const std::optional<SupportSurface>& support,
                      const FacetAnalysisParams& analysis, const CancelToken& cancel) {
  params.Validate();
  intrinsics.Validate();
  RequireFrame("depth_m", depth_m.width(), depth_m.height(), depth_m.channels(), intrinsics);
  FacetSet set;
  FacetTimings& t = set.timings;
  auto cancelled = [&] {
    if (!cancel.cancelled()) return false;
    images.labels.Resize(depth_m.width(), depth_m.height(), 1, 0);
    return true;
  };
  auto t0 = Clock::now();
  internal::ComputeDepthEdges(depth_m, params.depth_jump_m, images.depth_edges);
  t.edges_ms = MsSince(t0);
  if (cancelled()) return set;

  t0 = Clock::now();
  internal::ComputePoints(depth_m, intrinsics, images.scratch);
  if (params.normal_method == NormalMethod::kPcaWindow) {
    internal::ComputePcaNormals(params.normal_radius_px, params.normal_max_depth_diff_m,
                                images.scratch);
  } else {
    internal::ComputePclNormals(params.normal_radius_px, params.normal_max_depth_diff_m,
                                images.scratch);
  }
  t.normals_ms = MsSince(t0);
  if (cancelled()) return set;

  t0 = Clock::now();
  internal::ComputeNormalImages(images.scratch, images.depth_edges, images.normals_rgb,
                                images.overlay);
  t.overlay_ms = MsSince(t0);
  if (cancelled()) return set;

  t0 = Clock::now();
  internal::MeanShift(params, images);
  t.mean_shift_ms = MsSince(t0);
  if (cancelled()) return set;

  t0 = Clock::now();
  internal::ExtractRegions(params, images);
  t.regions_ms = MsSince(t0);
  if (cancelled()) return set;

  t0 = Clock::now();
  if (support) {
    set.support = *support;
  } else {
    auto fitted = internal::FitPlaneRansac(images.scratch.points_C, X_WC, 0.01, 2000);
    set.support = fitted ? *fitted : LowestPointPlane(images.scratch.points_C, X_WC);
  }
  set.facets = AnalyzeFacets(images.labels, depth_m, intrinsics, X_WC, set.support, analysis);
  t.analysis_ms = MsSince(t0);
  return set;
}

std::vector<Facet> AnalyzeFacets(const LabelImage& labels, const DepthImage& depth_m,
                                 const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC,
                                 const SupportSurface& support, const FacetAnalysisParams& params) {
  intrinsics.Validate();
  RequireFrame("labels", labels.width(), labels.height(), labels.channels(), intrinsics);
  RequireFrame("depth_m", depth_m.width(), depth_m.height(), depth_m.channels(), intrinsics);
  if (!(params.support_distance_m > 0))
    throw std::invalid_argument("FacetAnalysisParams.support_distance_m must be > 0");
  if (params.min_points < 3)
    throw std::invalid_argument(
        "FacetAnalysisParams.min_points = " + std::to_string(params.min_points) + ": must be >= 3");
  int max_label = 0;
  for (uint16_t l : labels.vector()) max_label = std::max<int>(max_label, l);
  std::vector<Facet> facets(max_label);
  for (int i = 0; i < max_label; ++i) facets[i].id = i + 1;
  std::vector<Eigen::Vector3d> normal_sums(max_label, Eigen::Vector3d::Zero());
  GatherFacetPixels(labels, depth_m, intrinsics, X_WC, facets, normal_sums);
  std::vector<double> heights;
  for (int i = 0; i < max_label; ++i)
    AnalyzeOne(X_WC, support, params, normal_sums[i], heights, facets[i]);
  return facets;
}

void AssessActions(std::vector<Facet>& facets, const FacetActionParams& params,
                   const ReachCheck& reach) {
  for (Facet& f : facets) {
    f.actions.clear();
    const bool no_axes = f.extent_m.isZero();
    std::string common;
    if (f.is_support)
      common = "the support surface, not an object";
    else if (f.top_height_m < 0)
      common = Cm(-f.top_height_m) + " below the support surface";
    else if (no_axes)
      common = "only " + std::to_string(f.points_W.size()) + " 3D points: too few for axes";
    for (const char* kind : {"grasp", "push", "pull"}) {
      FacetAction a;
      a.kind = kind;
      a.reason = common;
      if (a.reason.empty() && a.kind == "grasp") {
        if (f.grasp_width_m > params.max_grasp_width_m)
          a.reason =
              Cm(f.grasp_width_m) + " wide: the gripper opens " + Cm(params.max_grasp_width_m);
        else if (f.top_height_m < params.min_grasp_height_m)
          a.reason = Cm(f.top_height_m) + " high: too flat to grasp (under " +
                     Cm(params.min_grasp_height_m) + ")";
        else if (f.top_height_m > params.max_grasp_height_m)
          a.reason = Cm(f.top_height_m) + " high: too tall to grasp from above (over " +
                     Cm(params.max_grasp_height_m) + ")";
      } else if (a.reason.empty() && f.top_height_m < params.min_push_height_m) {
        a.reason =
            Cm(f.top_height_m) + " high: the fingertips need " + Cm(params.min_push_height_m);
      }
      if (a.reason.empty() && reach) a.reason = reach(a.kind, f);
      a.feasible = a.reason.empty();
      f.actions.push_back(std::move(a));
    }
  }
}

}  // namespace tandem::perception

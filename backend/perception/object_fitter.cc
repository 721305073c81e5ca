#include "perception/object_fitter.h"

#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_point_to_plane.h>
#include <pcl/registration/warp_point_rigid_3d.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <unordered_map>

#include "common/stopwatch.h"
#include "perception/internal_fit_points.h"
#include "perception/silhouette_fit.h"

namespace tandem::perception {
namespace {

using Clock = std::chrono::steady_clock;
using NormalCloud = pcl::PointCloud<pcl::PointNormal>;

void Require(bool ok, const char* field, double value, const char* limit) {
  if (!ok)
    throw std::invalid_argument(std::string("object fit: ") + field + " = " +
                                std::to_string(value) + " must be " + limit);
}

// Points bucketed in cubes of the query radius: "the nearest point within r" looks at 27
// cubes. Cheaper than a FLANN tree for this fixed-radius question, and without its per-query
// OpenMP region.
class RadiusGrid {
 public:
  RadiusGrid(const std::vector<Eigen::Vector3f>& points, float radius_m)
      : points_(points), inv_cell_(1.0f / radius_m), r_sq_(radius_m * radius_m) {
    std::vector<std::pair<uint64_t, uint32_t>> keyed(points.size());
    for (size_t i = 0; i < points.size(); ++i)
      keyed[i] = {Key(Cell(points[i])), static_cast<uint32_t>(i)};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    for (size_t i = 0; i < keyed.size(); ++i) {
      order_[i] = keyed[i].second;
      auto [it, fresh] = cells_.try_emplace(keyed[i].first, static_cast<uint32_t>(i), 0u);
      it->second.second = static_cast<uint32_t>(i + 1);
      (void)fresh;
    }
  }
  /** Squared distance to the nearest point if within the cell size, else a negative value. */
  float NearestSq(const Eigen::Vector3f& q) const { return Nearest(q, r_sq_).second; }
  /** Index and squared distance of the nearest point within sqrt(r_sq) (<= 2 cells), or -1. */
  std::pair<int, float> Nearest(const Eigen::Vector3f& q, float r_sq) const {
    const Eigen::Vector3i c = Cell(q);
    const int ring = r_sq <= r_sq_ ? 1 : 2;
    float best = r_sq;
    int found = -1;
    for (int dz = -ring; dz <= ring; ++dz)
      for (int dy = -ring; dy <= ring; ++dy)
        for (int dx = -ring; dx <= ring; ++dx) {
          const auto it = cells_.find(Key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (uint32_t k = it->second.first; k < it->second.second; ++k) {
            const float d = (points_[order_[k]] - q).squaredNorm();
            if (d <= best) best = d, found = static_cast<int>(order_[k]);
          }
        }
    return {found, found >= 0 ? best : -1.0f};
  }
  float cell_m() const { return 1.0f / inv_cell_; }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3f& p) const {
    return (p * inv_cell_).array().floor().cast<int>();
  }
  static uint64_t Key(const Eigen::Vector3i& c) {
    return (uint64_t(uint32_t(c.x()) & 0x1fffff) << 42) |
           (uint64_t(uint32_t(c.y()) & 0x1fffff) << 21) | uint64_t(uint32_t(c.z()) & 0x1fffff);
  }
  const std::vector<Eigen::Vector3f>& points_;
  float inv_cell_, r_sq_;
  std::vector<uint32_t> order_;
  std::unordered_map<uint64_t, std::pair<uint32_t, uint32_t>> cells_;
};

// ICP's correspondences from a RadiusGrid of the target instead of PCL's FLANN tree, whose
// per-query OpenMP region costs more than the search here (a futex call each).
class GridCorrespondences
    : public pcl::registration::CorrespondenceEstimation<pcl::PointNormal, pcl::PointNormal> {
 public:
  explicit GridCorrespondences(const RadiusGrid* grid) : grid_(grid) {}
  void determineCorrespondences(pcl::Correspondences& out, double max_distance) override {
    out.clear();
    if (!input_) return;
    const float r = std::min(static_cast<float>(max_distance), 2 * grid_->cell_m());
    for (size_t i = 0; i < input_->size(); ++i) {
      const auto [j, d2] = grid_->Nearest((*input_)[i].getVector3fMap(), r * r);
      if (j >= 0) out.emplace_back(static_cast<int>(i), j, d2);
    }
  }
  void determineReciprocalCorrespondences(pcl::Correspondences& out, double max_distance) override {
    determineCorrespondences(out, max_distance);
  }
  pcl::registration::CorrespondenceEstimationBase<pcl::PointNormal, pcl::PointNormal>::Ptr clone()
      const override {
    return pcl::make_shared<GridCorrespondences>(*this);
  }

 private:
  const RadiusGrid* grid_;
};

// The support frame S: z along the plane's normal, origin on the plane under `over_W`.
Eigen::Isometry3d SupportFrame(const SupportPlane& s, const Eigen::Vector3d& over_W) {
  const Eigen::Vector3d z = s.normal_W.normalized();
  const Eigen::Vector3d origin = over_W - (z.dot(over_W) - s.offset_m) * z;
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitY() - z.y() * z;
  x.normalize();
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() << x, z.cross(x), z;
  X_WS.translation() = origin;
  return X_WS;
}

// Upright placement of model frame O in S: base on the plane, turned by yaw.
Eigen::Isometry3d Upright(double x, double y, double yaw, double base_z) {
  return Eigen::Translation3d(x, y, -base_z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

double Yaw(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

// Everything one fit shares across models: the points (in S) and how the camera saw them.
struct FitContext {
  const FitView* view = nullptr;
  const ObjectFitParams* params = nullptr;
  Eigen::Isometry3d X_WS;
  Eigen::Isometry3d X_CS;  // S in the camera frame
  std::vector<Eigen::Vector3f> points_S;
  std::unique_ptr<RadiusGrid> points_grid;
  NormalCloud::Ptr icp_source_S;  // points_S thinned to at most kIcpPoints
  Eigen::Vector3d centroid_S = Eigen::Vector3d::Zero();
  double median_depth_m = 1;
  // Scratch of VisiblePoints, reused across calls.
  mutable std::vector<Eigen::Vector3f> p_C;
  mutable std::vector<int> cell_of;
  mutable std::vector<float> zbuf;
};

// ICP's correspondences come from a FLANN query per point: a few hundred spread points
// pin x, y and yaw as well as thousands do.
constexpr size_t kIcpPoints = 400;

// One model's search structures.
struct ModelContext {
  const PointModel* model = nullptr;
  NormalCloud::Ptr points_O;                        // samples with their normals
  pcl::search::KdTree<pcl::PointNormal>::Ptr tree;  // for ICP
  std::unique_ptr<RadiusGrid> grid;                 // for scoring
};

// The model points the camera sees with the model at X_SO: a z-buffer over cells about one
// sample spacing wide; a point is visible when it lies within a cell's depth spread of the
// nearest point in its cell. Where the measured depth is in front, something else occludes
// the model there: those points are left out (they neither support nor refute the pose).
std::vector<Eigen::Vector3f> VisiblePoints(const FitContext& ctx, const ModelContext& mc,
                                           const Eigen::Isometry3d& X_SO) {
  const auto& k = ctx.view->intrinsics;
  const double spacing = mc.model->point_spacing_m;
  const int cell = std::max(
      1, static_cast<int>(std::ceil(1.5 * spacing * k.fx_px / std::max(ctx.median_depth_m, 0.1))));
  const double tol_m = 2 * spacing + cell * ctx.median_depth_m / k.fx_px;
  const Eigen::Isometry3f X_CO = (ctx.X_CS * X_SO).cast<float>();
  const auto& model_points = mc.model->points_O;
  auto& p_C = ctx.p_C;
  auto& cell_of = ctx.cell_of;
  p_C.resize(model_points.size());
  cell_of.assign(model_points.size(), -1);
  // Cells of the projected points, then a z-buffer over their bounding box only.
  int cu0 = std::numeric_limits<int>::max(), cv0 = cu0, cu1 = -1, cv1 = -1;
  for (size_t i = 0; i < p_C.size(); ++i) {
    p_C[i] = X_CO * model_points[i];
    if (!(p_C[i].z() > 0.01f)) continue;
    const Eigen::Vector2d uv = k.Project(p_C[i].cast<double>());
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
    if (ctx.view->depth_m != nullptr) {
      const float d = ctx.view->depth_m->at(u, v);
      if (!(d > 0) || d < p_C[i].z() - ctx.params->inlier_distance_m) continue;
    }
    const int cu = u / cell, cv = v / cell;
    cell_of[i] = cv * 65536 + cu;
    cu0 = std::min(cu0, cu), cu1 = std::max(cu1, cu);
    cv0 = std::min(cv0, cv), cv1 = std::max(cv1, cv);
  }
  std::vector<Eigen::Vector3f> visible_S;
  if (cu1 < 0) return visible_S;
  const int gw = cu1 - cu0 + 1;
  ctx.zbuf.assign(static_cast<size_t>(gw) * (cv1 - cv0 + 1),
                  std::numeric_limits<float>::infinity());
  for (size_t i = 0; i < p_C.size(); ++i) {
    if (cell_of[i] < 0) continue;
    cell_of[i] = (cell_of[i] / 65536 - cv0) * gw + (cell_of[i] % 65536 - cu0);
    ctx.zbuf[cell_of[i]] = std::min(ctx.zbuf[cell_of[i]], p_C[i].z());
  }
  const Eigen::Isometry3f X_SO_f = X_SO.cast<float>();
  for (size_t i = 0; i < p_C.size(); ++i) {
    if (cell_of[i] >= 0 && p_C[i].z() <= ctx.zbuf[cell_of[i]] + tol_m)
      visible_S.push_back(X_SO_f * model_points[i]);
  }
  return visible_S;
}

// Scores the model at X_SO (ModelFitScore without model and X_WO).
ModelFitScore Score(const FitContext& ctx, const ModelContext& mc, const Eigen::Isometry3d& X_SO) {
  const float inlier_sq = static_cast<float>(std::pow(ctx.params->inlier_distance_m, 2));
  ModelFitScore s;
  const Eigen::Isometry3f X_OS = X_SO.inverse().cast<float>();
  size_t inliers = 0;
  double sum_sq = 0;
  for (const auto& q : ctx.points_S) {
    const float d2 = mc.grid->Nearest(X_OS * q, inlier_sq).second;
    if (d2 >= 0) ++inliers, sum_sq += d2;
  }
  s.inlier_fraction = ctx.points_S.empty() ? 0 : double(inliers) / ctx.points_S.size();
  s.rms_m = inliers > 0 ? std::sqrt(sum_sq / inliers) : 0;
  const std::vector<Eigen::Vector3f> visible = VisiblePoints(ctx, mc, X_SO);
  size_t covered = 0;
  for (const auto& v : visible) covered += ctx.points_grid->NearestSq(v) >= 0 ? 1 : 0;
  s.coverage = visible.empty() ? 0 : double(covered) / visible.size();
  const double a = s.inlier_fraction, b = s.coverage;
  s.fitness = a + b > 0 ? 2 * a * b / (a + b) : 0;
  return s;
}

// Initial alignment at one yaw: the visible part's centroid over the points' centroid.
Eigen::Isometry3d InitialPose(const FitContext& ctx, const ModelContext& mc, double yaw) {
  const double base_z = mc.model->base_z_m;
  // Start with the model's axis (its bounds' center) under the points' centroid.
  const Eigen::Vector3d c_O = mc.model->bounds_O.center().cast<double>();
  const Eigen::Vector2d c_rot = Eigen::Rotation2Dd(yaw) * c_O.head<2>();
  Eigen::Vector2d t = ctx.centroid_S.head<2>() - c_rot;
  for (int iter = 0; iter < 3; ++iter) {
    const std::vector<Eigen::Vector3f> vis =
        VisiblePoints(ctx, mc, Upright(t.x(), t.y(), yaw, base_z));
    if (vis.empty()) break;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const auto& v : vis) m += v.cast<double>();
    m /= static_cast<double>(vis.size());
    t += ctx.centroid_S.head<2>() - m.head<2>();
  }
  return Upright(t.x(), t.y(), yaw, base_z);
}

// ICP of the points (source) onto the model's samples (target), point to plane (the samples'
// normals), x-y-yaw only.
Eigen::Isometry3d RefineIcp(const FitContext& ctx, const ModelContext& mc,
                            const Eigen::Isometry3d& X_SO0) {
  const ObjectFitParams& p = *ctx.params;
  auto source = pcl::make_shared<NormalCloud>();
  pcl::transformPointCloud(*ctx.icp_source_S, *source, X_SO0.inverse().matrix().cast<float>());
  using Estimation =
      pcl::registration::TransformationEstimationPointToPlane<pcl::PointNormal, pcl::PointNormal>;
  auto estimation = pcl::make_shared<Estimation>();
  estimation->setWarpFunction(
      pcl::make_shared<pcl::registration::WarpPointRigid3D<pcl::PointNormal, pcl::PointNormal>>());
  pcl::IterativeClosestPoint<pcl::PointNormal, pcl::PointNormal> icp;
  icp.setTransformationEstimation(estimation);
  icp.setCorrespondenceEstimation(pcl::make_shared<GridCorrespondences>(mc.grid.get()));
  icp.setInputSource(source);
  icp.setInputTarget(mc.points_O);
  icp.setMaximumIterations(p.icp_iterations);
  // Converged when a step moves less than ~0.03 mm / 0.002 degrees.
  icp.setTransformationEpsilon(1e-9);
  icp.setEuclideanFitnessEpsilon(1e-10);
  NormalCloud aligned;
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  for (const double d : {p.icp_max_correspondence_m, p.icp_max_correspondence_m / 3}) {
    icp.setMaxCorrespondenceDistance(d);
    icp.align(aligned, T);
    T = icp.getFinalTransformation();
  }
  // Source points p_O = T * X_SO0^-1 * p_S, so the model sits at X_SO0 * T^-1; re-level it
  // (the warp keeps z and the rotation axis, up to float rounding).
  const Eigen::Isometry3d X_SO = X_SO0 * Eigen::Isometry3d(T.cast<double>()).inverse();
  return Upright(X_SO.translation().x(), X_SO.translation().y(), Yaw(X_SO), mc.model->base_z_m);
}

// The best pose of one model: initial alignments at every yaw, ICP from the best few.
ModelFitScore FitModel(const FitContext& ctx, const ModelContext& mc, const CancelToken& cancel) {
  const ObjectFitParams& p = *ctx.params;
  const int yaws = mc.model->symmetry == ModelSymmetry::kRotationalZ ? 1 : p.yaw_steps;
  std::vector<std::pair<double, Eigen::Isometry3d>> starts;
  // The visible part's centroid is least sure along the line of sight: starts also a little
  // nearer and farther (ICP from one start can stop in a local minimum, e.g. on a bowl's
  // inner wall).
  Eigen::Vector3d view_S = -(ctx.X_CS.inverse().translation() - ctx.centroid_S);
  view_S.z() = 0;
  view_S = view_S.norm() > 1e-6 ? view_S.normalized() : Eigen::Vector3d::UnitX();
  const double step = 1.5 * p.inlier_distance_m;
  for (int i = 0; i < yaws; ++i) {
    const Eigen::Isometry3d X = InitialPose(ctx, mc, 2 * M_PI * i / yaws);
    for (const double offset : {0.0, -step, step}) {
      if (offset != 0 && yaws > 1) continue;  // many yaws already spread the starts
      const Eigen::Isometry3d Xo = Eigen::Translation3d(offset * view_S) * X;
      starts.emplace_back(Score(ctx, mc, Xo).fitness, Xo);
    }
  }
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  ModelFitScore best;
  best.model = mc.model->name;
  best.fitness = 0;
  double best_key = -1;
  const int refine = std::min<int>(p.icp_candidates, static_cast<int>(starts.size()));
  for (int i = 0; i < refine && !cancel.cancelled(); ++i) {
    const Eigen::Isometry3d X_SO = RefineIcp(ctx, mc, starts[i].second);
    ModelFitScore s = Score(ctx, mc, X_SO);
    // Inlier counts are flat within the inlier band (a tapered glass slid by 3 mm still fits
    // as many points): between poses of one model, a lower RMS breaks near-ties.
    const double key = s.fitness - 0.01 * s.rms_m / p.inlier_distance_m;
    if (key > best_key) {
      best_key = key;
      s.model = mc.model->name;
      s.X_WO = ctx.X_WS * X_SO;
      best = s;
    }
  }
  best.fitness = std::max(best.fitness, 0.0);
  return best;
}

// Fills `ctx` for the points: the support frame S over their centroid, the points in S and
// their grid, the thinned ICP source, the centroid and its depth. In place: the grid refers to
// ctx.points_S.
void InitFitContext(FitContext& ctx, const std::vector<Eigen::Vector3f>& points_W,
                    const FitView& view, const SupportPlane& support,
                    const ObjectFitParams& params) {
  ctx.view = &view;
  ctx.params = &params;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  for (const auto& p : points_W) centroid_W += p.cast<double>();
  centroid_W /= static_cast<double>(points_W.size());
  ctx.X_WS = SupportFrame(support, centroid_W);
  ctx.X_CS = view.X_WC.inverse() * ctx.X_WS;
  const Eigen::Isometry3f X_SW = ctx.X_WS.inverse().cast<float>();
  std::vector<Eigen::Vector3f> points_S(points_W.size());
  for (size_t i = 0; i < points_W.size(); ++i) points_S[i] = X_SW * points_W[i];
  ctx.points_S = std::move(points_S);
  const float inlier = static_cast<float>(params.inlier_distance_m);
  ctx.points_grid = std::make_unique<RadiusGrid>(ctx.points_S, inlier);
  ctx.icp_source_S = pcl::make_shared<NormalCloud>();
  const size_t stride = (ctx.points_S.size() + kIcpPoints - 1) / kIcpPoints;
  for (size_t i = 0; i < ctx.points_S.size(); i += stride) {
    pcl::PointNormal q;
    q.getVector3fMap() = ctx.points_S[i];
    q.getNormalVector3fMap() = Eigen::Vector3f::Zero();
    ctx.icp_source_S->push_back(q);
  }
  ctx.centroid_S = ctx.X_WS.inverse() * centroid_W;
  ctx.median_depth_m = (view.X_WC.inverse() * centroid_W).z();
}

// One model's samples with their normals (ICP's target) and its scoring grid.
ModelContext MakeModelContext(const PointModel& model, const ObjectFitParams& params) {
  ModelContext mc;
  mc.model = &model;
  mc.points_O = pcl::make_shared<NormalCloud>();
  mc.points_O->resize(mc.model->points_O.size());
  for (size_t i = 0; i < mc.model->points_O.size(); ++i) {
    (*mc.points_O)[i].getVector3fMap() = mc.model->points_O[i];
    (*mc.points_O)[i].getNormalVector3fMap() = mc.model->normals_O[i];
  }
  // Cells of half the coarse ICP distance (at least the inlier distance): scoring looks one
  // cell around, the coarse ICP stage two.
  mc.grid = std::make_unique<RadiusGrid>(
      mc.model->points_O, std::max(static_cast<float>(params.inlier_distance_m),
                                   static_cast<float>(params.icp_max_correspondence_m / 2)));
  return mc;
}

ObjectFit Cancelled() {
  ObjectFit fit;
  fit.status = ObjectFitStatus::kCancelled;
  return fit;
}

ObjectFit NoFit(ObjectFit fit, std::string message) {
  fit.status = ObjectFitStatus::kNoFit;
  fit.message = std::move(message);
  return fit;
}

}  // namespace

const char* ObjectFitStatusName(ObjectFitStatus status) {
  switch (status) {
    case ObjectFitStatus::kOk:
      return "ok";
    case ObjectFitStatus::kNoFit:
      return "no_fit";
    case ObjectFitStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

void ObjectFitParams::Validate() const {
  Require(min_points >= 3, "min_points", min_points, ">= 3");
  Require(voxel_m >= 0 && voxel_m <= 0.02, "voxel_m", voxel_m, "in [0, 0.02]");
  Require(cluster_tolerance_m > 0, "cluster_tolerance_m", cluster_tolerance_m, "> 0");
  Require(outlier_neighbors >= 1, "outlier_neighbors", outlier_neighbors, ">= 1");
  Require(outlier_stddev > 0, "outlier_stddev", outlier_stddev, "> 0");
  Require(support_band_px >= 2, "support_band_px", support_band_px, ">= 2");
  Require(support_distance_m > 0, "support_distance_m", support_distance_m, "> 0");
  Require(support_max_tilt_deg > 0 && support_max_tilt_deg <= 60, "support_max_tilt_deg",
          support_max_tilt_deg, "in (0, 60]");
  Require(yaw_steps >= 1, "yaw_steps", yaw_steps, ">= 1");
  Require(icp_candidates >= 1, "icp_candidates", icp_candidates, ">= 1");
  Require(icp_max_correspondence_m > 0, "icp_max_correspondence_m", icp_max_correspondence_m,
          "> 0");
  Require(icp_iterations >= 1, "icp_iterations", icp_iterations, ">= 1");
  Require(inlier_distance_m > 0, "inlier_distance_m", inlier_distance_m, "> 0");
  Require(min_fitness >= 0 && min_fitness <= 1, "min_fitness", min_fitness, "in [0, 1]");
  Require(silhouette_depth_fraction >= 0 && silhouette_depth_fraction <= 1,
          "silhouette_depth_fraction", silhouette_depth_fraction, "in [0, 1]");
  Require(silhouette_min_iou > 0 && silhouette_min_iou <= 1, "silhouette_min_iou",
          silhouette_min_iou, "in (0, 1]");
}

ObjectFit FitObjectToPoints(const std::vector<Eigen::Vector3f>& points_W, const FitView& view,
                            const SupportPlane& support, const std::vector<PointModel>& models,
                            const ObjectFitParams& params, const CancelToken& cancel) {
  params.Validate();
  for (const PointModel& m : models) m.Validate();
  const auto t0 = Clock::now();
  ObjectFit fit;
  fit.used_points = static_cast<int>(points_W.size());
  fit.support_normal_W = support.normal_W;
  fit.support_offset_m = support.offset_m;
  if (fit.used_points < params.min_points)
    return NoFit(fit, "too few object points (" + std::to_string(fit.used_points) + " < " +
                          std::to_string(params.min_points) + ")");
  if (models.empty()) return NoFit(fit, "there are no models to fit");

  FitContext ctx;
  InitFitContext(ctx, points_W, view, support, params);

  for (const PointModel& model : models) {
    if (cancel.cancelled()) return Cancelled();
    const ModelContext mc = MakeModelContext(model, params);
    fit.scores.push_back(FitModel(ctx, mc, cancel));
  }
  if (cancel.cancelled()) return Cancelled();
  std::vector<size_t> order(fit.scores.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return fit.scores[a].fitness > fit.scores[b].fitness;
  });
  fit.model_index = static_cast<int>(order[0]);
  fit.best = fit.scores[order[0]];
  std::vector<ModelFitScore> sorted;
  sorted.reserve(order.size());
  for (size_t i : order) sorted.push_back(fit.scores[i]);
  fit.scores = std::move(sorted);
  fit.timing.match_ms = MsSince(t0);
  fit.timing.total_ms = fit.timing.match_ms;
  if (fit.best.fitness < params.min_fitness) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "no model fits well enough (best '%s': fitness %.3f < %.3f)",
                  fit.best.model.c_str(), fit.best.fitness, params.min_fitness);
    return NoFit(fit, buf);
  }
  fit.status = ObjectFitStatus::kOk;
  return fit;
}

ObjectFit FitObject(const Snapshot& snapshot, const Image<uint8_t>& mask,
                    const std::vector<PointModel>& models, const ObjectFitParams& params,
                    const CancelToken& cancel) {
  params.Validate();
  for (const PointModel& m : models) m.Validate();
  const auto t0 = Clock::now();
  const auto& cloud_C = snapshot.cloud_C;
  if (mask.width() != cloud_C.width || mask.height() != cloud_C.height)
    throw std::invalid_argument("mask: " + std::to_string(mask.width()) + "x" +
                                std::to_string(mask.height()) + " but the snapshot's cloud is " +
                                std::to_string(cloud_C.width) + "x" +
                                std::to_string(cloud_C.height));
  ObjectFit fit;
  // 1. The mask's 3D points, in W.
  Eigen::AlignedBox2i box;
  const internal::Cloud::Ptr raw = internal::MaskPoints(snapshot, mask, box);
  fit.mask_points = static_cast<int>(raw->size());
  fit.mask_pixels = static_cast<int>(std::count_if(mask.vector().begin(), mask.vector().end(),
                                                   [](uint8_t m) { return m >= 128; }));
  fit.timing.points_ms = MsSince(t0);
  if (fit.mask_pixels > 0 && fit.mask_points < params.silhouette_depth_fraction * fit.mask_pixels) {
    // Glass: almost no depth under the outline; the outline standing on the support is fitted.
    const auto t1 = Clock::now();
    const std::optional<SupportPlane> support = internal::FindSupport(snapshot, mask, box, params);
    fit.timing.support_ms = MsSince(t1);
    if (!support) {
      fit.timing.total_ms = MsSince(t0);
      return NoFit(fit, "little depth under the mask (" + std::to_string(fit.mask_points) + " of " +
                            std::to_string(fit.mask_pixels) +
                            " pixels) and no support plane around it for its outline");
    }
    SilhouetteFitParams sp;
    sp.min_iou = params.silhouette_min_iou;
    sp.yaw_steps = params.yaw_steps;
    ObjectFit outline = FitSilhouette(snapshot, mask, *support, models, sp);
    outline.method = "silhouette";
    outline.mask_points = fit.mask_points;
    outline.mask_pixels = fit.mask_pixels;
    outline.timing.points_ms = fit.timing.points_ms;
    outline.timing.support_ms = fit.timing.support_ms;
    outline.timing.total_ms = MsSince(t0);
    return outline;
  }
  if (fit.mask_points < params.min_points) {
    fit.timing.total_ms = MsSince(t0);
    return NoFit(fit, "too few 3D points under the mask (" + std::to_string(fit.mask_points) +
                          " < " + std::to_string(params.min_points) + ")");
  }
  if (cancel.cancelled()) return Cancelled();

  // 2. The support under the object.
  auto t1 = Clock::now();
  std::optional<SupportPlane> support = internal::FindSupport(snapshot, mask, box, params);
  fit.timing.support_ms = MsSince(t1);
  if (cancel.cancelled()) return Cancelled();

  // 3. Cleaning; without a plane the support is horizontal at the lowest point.
  t1 = Clock::now();
  std::vector<Eigen::Vector3f> points =
      internal::CleanPoints(raw, support ? &*support : nullptr, params);
  fit.timing.clean_ms = MsSince(t1);
  fit.support_found = support.has_value();
  if (!support) {
    float min_z = std::numeric_limits<float>::infinity();
    for (const auto& p : points) min_z = std::min(min_z, p.z());
    support = SupportPlane{Eigen::Vector3d::UnitZ(), points.empty() ? 0.0 : double(min_z)};
  }
  if (cancel.cancelled()) return Cancelled();

  // 4. Matching.
  FitView view{snapshot.intrinsics, snapshot.X_WC,
               snapshot.depth_m.empty() ? nullptr : &snapshot.depth_m};
  ObjectFit matched = FitObjectToPoints(points, view, *support, models, params, cancel);
  matched.mask_points = fit.mask_points;
  matched.support_found = fit.support_found;
  matched.timing.points_ms = fit.timing.points_ms;
  matched.timing.support_ms = fit.timing.support_ms;
  matched.timing.clean_ms = fit.timing.clean_ms;
  matched.timing.total_ms = MsSince(t0);
  return matched;
}

}  // namespace tandem::perception

// Paper 001's grasp repeatability experiment (section 5.3) with the compliant grasp in
// physics.
#include "experiment/grasp_trials.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>

#include "perception/facets.h"
#include "perception/points_target.h"
#include "render/render_thread.h"
#include "scene/natural_objects.h"
#include "scene/scene_robot.h"
#include "sensor/head_camera.h"
#include "sim/ground_truth.h"
#include "task/pick_runner.h"

namespace tandem::experiment {
namespace {

using task::PickRunner;
using task::PickRunnerParamsFor;

scene::SceneObject NaturalSceneObject(const std::string& uri) {
  const scene::NaturalObjectSpec spec = scene::ParseNaturalUri(uri);
  const scene::NaturalObject n = scene::MakeNaturalObject(spec);
  scene::SceneObject o;
  o.name = n.name;
  o.mesh_uri = uri;
  o.mesh = std::make_shared<const scene::TriMesh>(n.mesh);
  o.mass_kg = n.mass_kg;
  o.rgba = n.rgba;
  o.label = 1;
  return o;
}

void Validate(const GraspTrialsParams& p) {
  if (p.grasps_per_object < 1) throw std::invalid_argument("grasps_per_object must be >= 1");
  if (p.object_uris.empty()) throw std::invalid_argument("object_uris: give at least one object");
  if (!(p.error_min_m >= 0 && p.error_max_m >= p.error_min_m && p.error_max_m <= 0.1)) {
    throw std::invalid_argument("error_min_m, error_max_m: need 0 <= min <= max <= 0.1 m");
  }
  if (!(std::abs(p.axis_error_deg) <= 45)) {
    throw std::invalid_argument("axis_error_deg must be within [-45, 45]");
  }
  if (!(p.table_top_m > 0.2 && p.table_top_m < 1.2)) {
    throw std::invalid_argument("table_top_m must be in (0.2, 1.2) m");
  }
}

}  // namespace

scene::Scene CompliantArmScene(scene::Scene s, double table_top_m) {
  const double drop = s.table.X_WT.translation().z() - table_top_m;
  s.table.height_m -= drop;
  s.table.X_WT.translation().z() -= drop;
  for (auto& o : s.objects) o.X_WO.translation().z() -= drop;
  // The bin stands on the table to the right of the workspace, within the arm's reach.
  scene::Bin bin;
  bin.size_m = {0.20, 0.20, 0.06};
  bin.wall_m = 0.01;
  bin.p_W = {0.42, -0.22, table_top_m};
  s.bin = bin;
  return s;
}

Eigen::Vector3d CompliantArmDropPoint(const scene::Scene& s) {
  if (!s.bin) throw std::invalid_argument("CompliantArmDropPoint: the scene has no bin");
  // High enough that an object hanging up to 8 cm below the tool clears the rim.
  return s.bin->p_W + Eigen::Vector3d(0, 0, s.bin->size_m.z() + 0.09);
}

CompliantRequest GroundTruthGrasp(const scene::Scene& s, int i, const Eigen::Isometry3d& X_WO) {
  const scene::TriMesh& mesh = *s.objects[i].mesh;
  // In the world, so that a tilted object's top is its highest point: the centroid of the
  // vertices (x, y), the highest vertex (z), and the principal axis of the vertices'
  // covariance in the table plane.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double top_z = -1e9;
  for (const auto& p_O : mesh.positions) {
    const Eigen::Vector3d p_W = X_WO * p_O.cast<double>();
    mean += p_W.head<2>();
    top_z = std::max(top_z, p_W.z());
  }
  mean /= static_cast<double>(mesh.positions.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p_O : mesh.positions) {
    const Eigen::Vector2d d = (X_WO * p_O.cast<double>()).head<2>() - mean;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
  const Eigen::Vector2d a_W = eig.eigenvectors().col(1);
  const double table_z = s.table.X_WT.translation().z();
  CompliantRequest r;
  r.action = "grasp";
  r.target_W = Eigen::Vector3d(mean.x(), mean.y(), top_z);
  r.axis_W = Eigen::Vector3d(a_W.x(), a_W.y(), 0);
  r.support_n_W = Eigen::Vector3d::UnitZ();
  r.support_d = -table_z;
  r.top_height_m = std::max(0.0, top_z - table_z);
  return r;
}

namespace {

/**
 * The target from the 3D points (of facet `facet_label`, or of any pixel for -1) that stand
 * 1..30 cm above the support within 6 cm (along it) of `seed_W`: their centroid at the highest
 * one's height, their principal axis in the plane, their width across it (as the clearing task's
 * uncovered object).
 */
std::optional<CompliantRequest> PointsGrasp(const Snapshot& snap, const LabelImage& facets,
                                            int facet_label, const perception::SupportSurface& s,
                                            const Eigen::Vector3d& seed_W) {
  const Eigen::Vector3d n = s.n_W.normalized();
  std::vector<Eigen::Vector3d> blob;
  for (int v = 0; v < snap.depth_m.height(); ++v) {
    for (int u = 0; u < snap.depth_m.width(); ++u) {
      const float d = snap.depth_m.at(u, v);
      if (!(d > 0) || (facet_label >= 0 && facets.at(u, v) != facet_label)) continue;
      const Eigen::Vector3d p = snap.X_WC * snap.intrinsics.Backproject(u, v, d);
      const double h = s.Height(p);
      Eigen::Vector3d off = p - seed_W;
      off -= off.dot(n) * n;
      if (h >= 0.01 && h <= 0.30 && off.norm() < 0.06) blob.push_back(p);
    }
  }
  const auto t = perception::TargetFromPoints(blob, s);
  if (!t) return std::nullopt;
  CompliantRequest r;
  r.action = "grasp";
  r.target_W = t->target_W;
  r.axis_W = t->axis_W;
  r.support_n_W = n;
  r.support_d = s.d;
  r.top_height_m = t->top_height_m;
  r.grasp_width_m = t->width_m;
  return r;
}

}  // namespace

std::optional<CompliantRequest> FacetGrasp(const Snapshot& snap, uint16_t label, std::string* why,
                                           std::string* source) {
  perception::FacetImages images;
  const perception::FacetSet set = perception::DetectFacets(
      snap.depth_m, snap.intrinsics, snap.X_WC, perception::FacetParams{}, images);
  // The operator's pick: the facet with the most pixels on the object; and where the operator
  // points (the object's pixel nearest the middle of its pixels that has depth).
  std::vector<int> on(set.facets.size() + 1, 0);
  const auto& facet_px = images.labels.vector();
  const auto& truth_px = snap.labels->vector();
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  int truth = 0;
  for (size_t i = 0; i < facet_px.size() && i < truth_px.size(); ++i) {
    if (truth_px[i] != label) continue;
    ++truth;
    const size_t w = static_cast<size_t>(snap.depth_m.width());
    const size_t row = i / w, col = i % w;
    mid += Eigen::Vector2d(static_cast<double>(col), static_cast<double>(row));
    if (facet_px[i] > 0 && facet_px[i] < on.size()) ++on[facet_px[i]];
  }
  if (truth == 0) {
    *why = "the object is not in the snapshot";
    return std::nullopt;
  }
  mid /= truth;
  int best = 0, any = 0;
  for (const auto& f : set.facets) {
    if (!f.is_support && on[f.id] > (best ? on[best] : 0)) best = f.id;
    if (on[f.id] > (any ? on[any] : 0)) any = f.id;
  }
  if (best > 0) {
    const perception::Facet& f = set.facets[best - 1];
    // A facet is one face of a stone: the grasp aims at the stone it belongs to, the points
    // standing above the support around the facet's COG (paper 001's compliant grasp then
    // centres itself on the contact).
    if (auto around = PointsGrasp(snap, images.labels, -1, set.support, f.cog_W)) {
      *source = "facet " + std::to_string(best) + " (" + std::to_string(on[best]) +
                " px on it): the points above the support around its COG";
      return around;
    }
    CompliantRequest r;
    r.action = "grasp";
    r.target_W = f.cog_W;
    r.axis_W = f.axes_W.col(0);
    r.support_n_W = set.support.n_W;
    r.support_d = set.support.d;
    r.top_height_m = f.top_height_m;
    r.grasp_width_m = f.grasp_width_m;
    *source = "facet " + std::to_string(best) + " (" + std::to_string(on[best]) + " px on it)";
    return r;
  }
  // The object merged into the support's facet (a low stone seen from afar): the operator
  // points at it, and the robot takes that facet's points standing above the support there.
  std::optional<Eigen::Vector3d> seed;
  double best_d = 1e9;
  for (int v = 0; v < snap.depth_m.height(); ++v) {
    for (int u = 0; u < snap.depth_m.width(); ++u) {
      const size_t i = static_cast<size_t>(v) * snap.depth_m.width() + u;
      const float d = snap.depth_m.at(u, v);
      if (truth_px[i] != label || !(d > 0)) continue;
      const double dist = (Eigen::Vector2d(u, v) - mid).norm();
      if (dist < best_d) {
        best_d = dist;
        seed = snap.X_WC * snap.intrinsics.Backproject(u, v, d);
      }
    }
  }
  auto r =
      seed && any > 0 ? PointsGrasp(snap, images.labels, any, set.support, *seed) : std::nullopt;
  if (!r) {
    *why = "no facet lies on the object and no points stand above the support where it is (" +
           std::to_string(set.facets.size()) + " facets)";
    return std::nullopt;
  }
  *source = "points above the support at the operator's point (facet " + std::to_string(any) +
            ", the support's, holds the object)";
  return r;
}

GraspTrialsResult RunGraspTrials(const GraspTrialsParams& p, const CancelToken& cancel) {
  Validate(p);
  const std::string path =
      p.scene_path.empty() ? (scene::DefaultScenePath().parent_path() / "arm_table.json").string()
                           : p.scene_path;
  scene::Scene base = CompliantArmScene(scene::LoadSceneFile(path), p.table_top_m);
  const scene::RobotModel robot = scene::LoadPlacedRobot(base.robot);
  const std::vector<double> q_home = scene::InitialJointPositions(robot, base.robot);
  const Eigen::Vector3d drop_W = CompliantArmDropPoint(base);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  GraspTrialsResult result;
  std::unique_ptr<render::RenderThread> render;
  if (!p.oracle) {
    render::RendererParams rp;
    rp.platform = p.egl_platform;
    render = std::make_unique<render::RenderThread>(rp);
  }
  uint64_t frames = 0;
  for (const std::string& uri : p.object_uris) {
    scene::Scene s = base;
    scene::SceneObject o = NaturalSceneObject(uri);
    o.X_WO = Eigen::Translation3d(p.object_xy_W.x(), p.object_xy_W.y(), p.table_top_m) *
             Eigen::AngleAxisd(p.object_yaw_rad, Eigen::Vector3d::UnitZ());
    s.objects = {o};
    PickRunner runner(s, robot, q_home, PickRunnerParamsFor(robot));
    runner.Settle();
    std::unique_ptr<sensor::HeadCamera> camera;
    if (render) {
      camera = std::make_unique<sensor::HeadCamera>(s, robot, *render,
                                                    sensor::RgbdCameraParams::Kinect());
    }
    // The fixed pose is where the object settled the first time; each trial starts from it.
    const Eigen::Isometry3d X_WO0 = sim::TrueObjectPoses(runner.world())[0];
    for (const bool with_error : {false, true}) {
      if (with_error && !p.with_error) continue;
      for (int k = 0; k < p.grasps_per_object; ++k) {
        if (cancel.cancelled()) return result;
        runner.ResetObject(0, X_WO0);
        GraspTrial t;
        t.object = o.name;
        t.trial = k;
        t.with_error = with_error;
        CompliantRequest r;
        if (camera) {
          // What the arm's camera sees now (the simulated sensor renders the physics state).
          const Snapshot snap = camera->Capture(runner.world().joint_positions(),
                                                sim::TrueObjectPoses(runner.world()), true,
                                                p.seed * 100000 + ++frames);
          std::string why;
          const auto facet = FacetGrasp(snap, s.objects[0].label, &why, &t.target_source);
          if (!facet) {
            t.outcome.status = task::CompliantStatus::kFailed;
            t.outcome.reason = "perception: " + why;
            (with_error ? result.error_trials : result.exact_trials)++;
            result.trials.push_back(std::move(t));
            continue;
          }
          r = *facet;
        } else {
          r = GroundTruthGrasp(s, 0, X_WO0);
          t.target_source = "ground truth";
        }
        if (with_error) {
          t.position_error_m = p.error_min_m + (p.error_max_m - p.error_min_m) * unit(rng);
          const double dir = 2 * M_PI * unit(rng);
          t.axis_error_rad = (unit(rng) < 0.5 ? -1 : 1) * p.axis_error_deg * M_PI / 180;
          r.target_W += t.position_error_m * Eigen::Vector3d(std::cos(dir), std::sin(dir), 0);
          r.axis_W = Eigen::AngleAxisd(t.axis_error_rad, Eigen::Vector3d::UnitZ()) * r.axis_W;
        }
        r.drop_W = drop_W;
        r.origin = "cli";
        t.outcome = runner.RunCompliant(r, cancel);
        t.success = t.outcome.success() && t.outcome.lifted && t.outcome.in_bin;
        (with_error ? result.error_trials : result.exact_trials)++;
        if (t.success) (with_error ? result.error_successes : result.exact_successes)++;
        result.trials.push_back(std::move(t));
      }
    }
  }
  return result;
}

}  // namespace tandem::experiment

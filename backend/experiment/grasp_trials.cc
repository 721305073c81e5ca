// Paper 001's grasp repeatability experiment (section 5.3) with the compliant grasp in
// physics.
#include "experiment/grasp_trials.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "scene/natural_objects.h"
#include "scene/scene_robot.h"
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
  for (const std::string& uri : p.object_uris) {
    scene::Scene s = base;
    scene::SceneObject o = NaturalSceneObject(uri);
    o.X_WO = Eigen::Translation3d(p.object_xy_W.x(), p.object_xy_W.y(), p.table_top_m) *
             Eigen::AngleAxisd(p.object_yaw_rad, Eigen::Vector3d::UnitZ());
    s.objects = {o};
    PickRunner runner(s, robot, q_home, PickRunnerParamsFor(robot));
    runner.Settle();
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
        CompliantRequest r = GroundTruthGrasp(s, 0, X_WO0);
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

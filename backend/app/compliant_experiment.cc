// Paper 001's grasp repeatability experiment (section 5.3) with the compliant grasp in
// physics, and `tandem grasp-trials`.
#include "app/compliant_experiment.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "app/cli_args.h"
#include "app/task_names.h"
#include "app/wire_outcomes.h"
#include "scene/natural_objects.h"
#include "scene/scene_robot.h"

namespace tandem::app {
namespace {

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
    const Eigen::Isometry3d X_WO0 = runner.world().ObjectPoses()[0];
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

std::string GraspTrialsToJson(const GraspTrialsResult& r) {
  nlohmann::json j;
  j["exact"] = {{"successes", r.exact_successes}, {"trials", r.exact_trials}};
  j["with_error"] = {{"successes", r.error_successes}, {"trials", r.error_trials}};
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : r.trials) {
    trials.push_back({{"object", t.object},
                      {"trial", t.trial},
                      {"with_error", t.with_error},
                      {"position_error_m", t.position_error_m},
                      {"axis_error_rad", t.axis_error_rad},
                      {"success", t.success},
                      {"outcome", CompliantOutcomeJson(t.outcome)}});
  }
  j["trials"] = trials;
  return j.dump(2);
}

const char* const kGraspTrialsUsage =
    "tandem grasp-trials [--scene FILE (arm_table.json)] [--objects URI,URI...] [--grasps N (5)]\n"
    "                    [--seed S (1)] [--error-min-m M (0.01)] [--error-max-m M (0.02)]\n"
    "                    [--axis-error-deg D (5)] [--table-top-m H (0.60)] [--no-error]\n"
    "                    [--json FILE]\n"
    "Paper 001's grasp repeatability experiment in physics: each natural object (default 3\n"
    "rocks, a brick, a piece of wood) is set at one fixed pose on the fixed arm's table and\n"
    "grasped N times with the compliant grasp (guarded move, closing in compliance with the\n"
    "wrist force, lift), carried to the bin and dropped; the object is reset to the same pose\n"
    "before each grasp. The target is the object's top-face center and principal axis from\n"
    "its known pose, then the same with an injected error (position offset in [min, max] m in\n"
    "a random direction, axis turned by +-D degrees; drawn from --seed). Success = lifted and\n"
    "in the bin. Prints a table and the JSON (also to --json). Exit 0 when it ran, 2 for bad\n"
    "options.";

int RunGraspTrialsCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene").Option("objects").Option("grasps").Option("seed").Option("error-min-m");
  args.Option("error-max-m").Option("axis-error-deg").Option("table-top-m").Option("json");
  args.Flag("no-error");
  args.Parse(argv);
  if (!args.positional().empty()) {
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  }
  GraspTrialsParams p;
  p.scene_path = args.GetOr("scene", "");
  if (const auto objects = args.Get("objects")) {
    p.object_uris.clear();
    size_t start = 0;
    while (start <= objects->size()) {
      const size_t end = std::min(objects->find(',', start), objects->size());
      if (end > start) p.object_uris.push_back(objects->substr(start, end - start));
      start = end + 1;
    }
    for (const auto& uri : p.object_uris) {
      try {
        scene::ParseNaturalUri(uri);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--objects: ") + e.what());
      }
    }
    if (p.object_uris.empty()) throw UsageError("--objects: give at least one natural: URI");
  }
  p.grasps_per_object = args.GetInt("grasps", 5, 1, 100);
  p.seed = static_cast<uint64_t>(args.GetInt("seed", 1, 0, 1 << 30));
  p.error_min_m = args.GetDouble("error-min-m", 0.01, 0, 0.1);
  p.error_max_m = args.GetDouble("error-max-m", 0.02, 0, 0.1);
  if (p.error_max_m < p.error_min_m) {
    throw UsageError("--error-max-m must be >= --error-min-m");
  }
  p.axis_error_deg = args.GetDouble("axis-error-deg", 5, 0, 45);
  p.table_top_m = args.GetDouble("table-top-m", 0.60, 0.3, 1.0);
  p.with_error = !args.Has("no-error");
  const GraspTrialsResult r = RunGraspTrials(p);
  std::printf("%-10s %-5s %-6s %-9s %-8s %-14s %-7s %s\n", "object", "trial", "error", "offset_cm",
              "axis_deg", "status", "in_bin", "reason");
  for (const auto& t : r.trials) {
    std::printf("%-10s %-5d %-6s %-9.2f %-8.1f %-14s %-7s %s\n", t.object.c_str(), t.trial,
                t.with_error ? "yes" : "no", 100 * t.position_error_m,
                t.axis_error_rad * 180 / M_PI, t.outcome.status.c_str(),
                t.outcome.in_bin ? "yes" : "no", t.outcome.reason.c_str());
  }
  std::printf("exact target: %d / %d grasps lifted and dropped in the bin (paper 001: 24 / 25)\n",
              r.exact_successes, r.exact_trials);
  if (p.with_error) {
    std::printf("with %.0f-%.0f cm / %.0f deg error: %d / %d\n", 100 * p.error_min_m,
                100 * p.error_max_m, p.axis_error_deg, r.error_successes, r.error_trials);
  }
  const std::string json = GraspTrialsToJson(r);
  if (const auto path = args.Get("json")) {
    FILE* f = std::fopen(path->c_str(), "w");
    if (!f) throw std::runtime_error("--json: cannot write " + *path);
    std::fputs(json.c_str(), f);
    std::fclose(f);
  }
  std::printf("%s\n", json.c_str());
  return 0;
}

}  // namespace tandem::app

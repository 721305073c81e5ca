#include "experiment/pick_experiment.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "common/stopwatch.h"
#include "experiment/oracle_world.h"
#include "grasp/object_database.h"
#include "perception/graph_cut_segmenter.h"
#include "render/render_thread.h"
#include "scene/body_boxes.h"
#include "scene/scene_robot.h"
#include "sensor/head_camera.h"
#include "sim/sim_world.h"
#include "task/planning_world.h"

namespace tandem::experiment {
namespace {

using task::DriveOutcome;
using task::DriveRequest;
using task::PickOutcome;
using task::PickRequest;
using task::PickRunner;
using task::PickRunnerParams;
using task::PickStatus;
using task::StageStatus;

using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// One trial.

/** What every trial of one scene shares. */
struct SceneContext {
  int index = 0;
  std::string name;
  const scene::Scene* scene = nullptr;  ///< the settled scene, as its file reads back
  const scene::RobotModel* robot = nullptr;
  std::vector<double> q_home;
  const grasp::ObjectDatabase* db = nullptr;
  const ExperimentParams* params = nullptr;
};

Image<uint8_t> TruthOf(const Snapshot& snap, uint16_t label, int* pixels) {
  Image<uint8_t> truth(snap.color.width(), snap.color.height(), 1, 0);
  *pixels = 0;
  if (!snap.labels) return truth;
  const auto& labels = snap.labels->vector();
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != label) continue;
    truth.vector()[i] = 255;
    ++*pixels;
  }
  return truth;
}

const char* SegStatusName(perception::SegmentationStatus s) {
  switch (s) {
    case perception::SegmentationStatus::kOk:
      return "ok";
    case perception::SegmentationStatus::kCancelled:
      return "cancelled";
    case perception::SegmentationStatus::kNoBackground:
      return "no_background";
    case perception::SegmentationStatus::kEmpty:
      return "empty";
  }
  return "?";
}

void Select(const SceneContext& c, const Snapshot& snap, int object, uint64_t seed,
            ExperimentTrial& t, Image<uint8_t>& mask) {
  const ExperimentParams& p = *c.params;
  const Image<uint8_t> truth = TruthOf(snap, c.scene->objects[object].label, &t.selection.truth_px);
  t.visible = t.selection.truth_px > 0;
  if (!t.visible) return;
  const bool depth = !snap.depth_m.empty() && p.mode != perception::SegmentationMode::kColor;
  perception::SegmentationSession session(snap.color, depth ? snap.depth_m : DepthImage{});
  const perception::SimulatedSelection sel = perception::SimulateSelection(
      session, truth, depth ? p.mode : perception::SegmentationMode::kColor, p.operator_params,
      seed);
  SelectionEffort& e = t.selection;
  e.rect = sel.request.rect;
  e.strokes = sel.strokes();
  e.iou_trace = sel.iou_trace;
  e.iou = sel.iou();
  e.reached = sel.reached;
  e.status = SegStatusName(sel.result.status);
  e.segment_ms = sel.segment_ms;
  mask = sel.result.mask;
}

/** The last pick of a trial, and the last one that moved the arm. */
struct Picks {
  std::optional<PickOutcome> last, last_executed;
};

/**
 * What the robot plans on in a trial: the world model of the trial's snapshot (taken from
 * home, the robot's body filtered out at those joints) with the fit added; or nullopt when
 * the experiment plans on the simulator's truth (ExperimentParams::plan_on_truth).
 */
struct TrialWorld {
  std::optional<task::PlanningWorld> world;
  int id = -1;  ///< the fit's id in it
};

TrialWorld PerceiveTrial(const SceneContext& c, const Snapshot& snap,
                         const grasp::ObjectModel& model, const perception::ModelFitScore& fit) {
  TrialWorld tw;
  if (c.params->plan_on_truth) return tw;
  perception::WorldModel wm;
  wm.Update(snap, scene::RobotBodyBoxes(*c.robot, c.q_home, c.scene->robot.X_WB, 0.03));
  tw.id = wm.AddObject(task::PerceivedFit(model, fit.X_WO, fit.fitness, snap.id));
  tw.world = task::PlanningWorldFrom(wm, *c.db, c.scene->robot);
  return tw;
}

/** The fitted model's grasps, best first, until one lifts (planned on the trial's world). */
void TryGrasps(PickRunner& runner, const grasp::ObjectModel& model, const Eigen::Isometry3d& X_WO,
               const TrialWorld& tw, int max_executed, bool after_drive, ExperimentTrial& t,
               Picks& picks) {
  for (size_t i = 0; i < model.grasps.size(); ++i) {
    const auto& g = model.grasps[i];
    PickRequest request;
    if (tw.world) {
      request.perceived_object = tw.id;
      request.grasp_index = static_cast<int>(i);
    } else {
      // The oracle: the true scene as the planning world, the true object the target, the
      // fitted grasp posed by the fit.
      request = OraclePick(runner, t.object).value();
      request.X_WG = X_WO * g.X_OG;
      request.opening_m = g.pregrasp_opening_m;
    }
    PickOutcome o = runner.Run(request);
    ++t.grasps_planned;
    // Both stages are planned before anything moves: a pre-grasp that ran means the arm moved.
    const bool executed = !o.stages.empty() && o.stages.front().status == StageStatus::kDone;
    if (executed) ++t.grasps_executed;
    t.attempts.push_back({static_cast<int>(i), g.kind, o.status, executed, after_drive, o.wall_s});
    t.minor_collisions += static_cast<int>(o.minor_collisions.size());
    t.major_collisions += static_cast<int>(o.major_collisions.size());
    picks.last = o;
    if (executed) picks.last_executed = o;
    if (o.lifted || o.status == PickStatus::kCancelled) break;
    if (executed && t.grasps_executed >= max_executed) break;
  }
}

/**
 * Picks with the fitted model's grasps in a fresh world; when the arm reaches none of them
 * from where the base stands, the base drives (PickRunner::Drive) and they are tried again.
 */
void Pick(const SceneContext& c, const grasp::ObjectModel& model, const Eigen::Isometry3d& X_WO,
          const TrialWorld& tw, ExperimentTrial& t) {
  const ExperimentParams& p = *c.params;
  const auto t0 = Clock::now();
  PickRunnerParams rp = p.pick;
  rp.grasp_cache_dir = p.grasp_cache_dir.string();
  PickRunner runner(*c.scene, *c.robot, c.q_home, rp);
  if (tw.world) runner.SetPlanningWorld(*tw.world);
  Picks picks;
  TryGrasps(runner, model, X_WO, tw, p.max_executed_grasps, false, t, picks);
  std::string drive_reason;
  if (picks.last && !picks.last_executed && p.drive_if_needed) {
    DriveRequest drive;
    drive.reach_perceived = tw.world ? tw.id : OracleObjectIndex(runner, t.object);
    const DriveOutcome d = runner.Drive(drive);
    t.drive_status = d.status;
    t.drive_distance_m = d.distance_m;
    drive_reason = d.reason;
    if (d.success()) TryGrasps(runner, model, X_WO, tw, p.max_executed_grasps, true, t, picks);
  }
  t.pick_wall_s = SecondsSince(t0);
  if (!picks.last) {
    t.status = "no_grasps";
    t.reason = "model '" + model.name + "' has no grasps";
    return;
  }
  const PickOutcome& o = picks.last_executed ? *picks.last_executed : *picks.last;
  // The judge names the object the pick went for; another one lifted is not this trial's.
  const bool other = tw.world && picks.last_executed && o.object != t.object;
  t.lifted = o.lifted && !other;
  t.placed = o.placed && !other;
  t.pick = o;
  if (!picks.last_executed) {
    t.status = "unreachable";
    t.reason = "none of " + std::to_string(t.grasps_planned) +
               " fitted grasps could be planned; the last: " + o.reason;
    if (t.drive_status) {
      t.reason += std::string("; drive: ") + task::StatusName(*t.drive_status) + " " + drive_reason;
    }
    return;
  }
  if (other) {
    t.status = "wrong_object";
    t.reason = "the pick went for '" + (o.object.empty() ? std::string("nothing") : o.object) +
               "' (the judge's nearest object to the fit)";
    return;
  }
  // A later stage that could not be planned is a planning failure of this pick, not an
  // object out of reach.
  t.status = task::StatusName(o.status == PickStatus::kUnreachable ? PickStatus::kPlanningFailed
                                                                   : o.status);
  t.reason = o.reason;
}

ExperimentTrial RunTrial(const SceneContext& c, const Snapshot& snap, int object, uint64_t seed) {
  const auto t0 = Clock::now();
  const scene::SceneObject& obj = c.scene->objects[object];
  ExperimentTrial t;
  t.scene_index = c.index;
  t.scene = c.name;
  t.object = obj.name;
  Image<uint8_t> mask;
  Select(c, snap, object, seed, t, mask);
  if (!t.visible) {
    t.status = "not_visible";
    t.reason = "no pixel of the object in the head camera's snapshot";
    t.wall_s = SecondsSince(t0);
    return t;
  }
  const auto t_fit = Clock::now();
  const perception::ObjectFit fit =
      perception::FitObject(snap, mask, c.db->point_models(), c.params->fit);
  t.fit_ms = 1e3 * SecondsSince(t_fit);
  t.fit_status = perception::ObjectFitStatusName(fit.status);
  t.fitness = fit.best.fitness;
  if (fit.status != perception::ObjectFitStatus::kOk || fit.model_index < 0) {
    t.status = "no_fit";
    t.reason = fit.message;
    t.wall_s = SecondsSince(t0);
    return t;
  }
  const grasp::ObjectModel& model = c.db->models()[fit.model_index];
  t.fit_model = model.name;
  t.model_correct = model.mesh_uri == obj.mesh_uri;
  t.position_error_m = (fit.best.X_WO.translation() - obj.X_WO.translation()).norm();
  Pick(c, model, fit.best.X_WO, PerceiveTrial(c, snap, model, fit.best), t);
  t.wall_s = SecondsSince(t0);
  return t;
}

/** Runs trials on `jobs` threads; results in `order`'s order; the first exception rethrown. */
std::vector<ExperimentTrial> RunTrials(const SceneContext& c,
                                       const std::vector<std::shared_ptr<const Snapshot>>& snaps,
                                       const std::vector<int>& objects,
                                       const std::vector<uint64_t>& seeds, int jobs,
                                       const std::function<void(const ExperimentTrial&)>& progress,
                                       const CancelToken& cancel) {
  std::vector<ExperimentTrial> out(objects.size());
  std::vector<bool> done(objects.size(), false);
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  auto work = [&] {
    for (size_t k; (k = next.fetch_add(1)) < objects.size();) {
      if (cancel.cancelled()) return;
      try {
        ExperimentTrial t = RunTrial(c, *snaps[k], objects[k], seeds[k]);
        std::lock_guard<std::mutex> lock(mu);
        out[k] = std::move(t);
        done[k] = true;
        if (progress) progress(out[k]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = objects.size();
      }
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(jobs, static_cast<int>(objects.size()));
  for (int i = 1; i < n; ++i) threads.emplace_back(work);
  work();
  for (auto& th : threads) th.join();
  if (error) std::rethrow_exception(error);
  std::vector<ExperimentTrial> finished;
  for (size_t k = 0; k < out.size(); ++k)
    if (done[k]) finished.push_back(std::move(out[k]));
  return finished;
}

void ValidateParams(const ExperimentParams& p) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("ExperimentParams." + what);
  };
  if (p.scenes < 1 || p.scenes > 100)
    fail("scenes = " + std::to_string(p.scenes) + " is out of range [1, 100]");
  if (p.jobs < 1 || p.jobs > 16)
    fail("jobs = " + std::to_string(p.jobs) + " is out of range [1, 16]");
  if (p.max_executed_grasps < 1)
    fail("max_executed_grasps = " + std::to_string(p.max_executed_grasps) + " must be >= 1");
  p.operator_params.Validate();
  p.fit.Validate();
}

/** Objects that moved more than 1 cm or tilted more than ~8 degrees while settling. */
/** The indices in `base` of the objects p names (all when none), sorted; throws for a name. */
std::vector<int> ObjectIndices(const scene::Scene& base, const ExperimentParams& p) {
  std::vector<int> objects;
  for (const auto& name : p.objects) {
    int found = -1;
    for (size_t i = 0; i < base.objects.size(); ++i)
      if (base.objects[i].name == name) found = static_cast<int>(i);
    if (found < 0) {
      std::string names;
      for (const auto& o : base.objects) names += (names.empty() ? "" : ", ") + o.name;
      std::string message = "objects: no object '" + name + "' in " + p.base_scene.string();
      message += " (objects: " + names + ")";
      throw std::invalid_argument(message);
    }
    objects.push_back(found);
  }
  if (objects.empty())
    for (size_t i = 0; i < base.objects.size(); ++i) objects.push_back(static_cast<int>(i));
  std::sort(objects.begin(), objects.end());
  objects.erase(std::unique(objects.begin(), objects.end()), objects.end());
  return objects;
}

std::vector<Eigen::Isometry3d> ObjectPoses(const scene::Scene& s) {
  std::vector<Eigen::Isometry3d> X_WO;
  for (const auto& o : s.objects) X_WO.push_back(o.X_WO);
  return X_WO;
}

std::vector<std::string> Unsettled(const scene::Scene& before, const scene::Scene& after) {
  std::vector<std::string> out;
  for (size_t i = 0; i < before.objects.size(); ++i) {
    const auto& a = before.objects[i].X_WO;
    const auto& b = after.objects[i].X_WO;
    const double moved = (a.translation() - b.translation()).norm();
    const double tilt = (a.linear().col(2)).dot(b.linear().col(2));
    if (moved > 0.01 || tilt < 0.99) out.push_back(before.objects[i].name);
  }
  return out;
}

std::filesystem::path SceneDir(const ExperimentParams& p) {
  if (!p.scene_dir.empty()) return p.scene_dir;
  const auto stamp = std::chrono::system_clock::now().time_since_epoch().count();
  return std::filesystem::temp_directory_path() /
         ("tandem-experiment-" + std::to_string(getpid()) + "-" + std::to_string(stamp));
}

}  // namespace

ExperimentResult RunExperiment(const ExperimentParams& params_in,
                               const std::function<void(const ExperimentTrial&)>& progress,
                               const CancelToken& cancel) {
  const auto t0 = Clock::now();
  ExperimentResult result;
  result.params = params_in;
  ExperimentParams& p = result.params;
  ValidateParams(p);
  if (p.base_scene.empty()) p.base_scene = scene::DefaultScenePath();
  if (p.grasp_cache_dir.empty())
    p.grasp_cache_dir = std::filesystem::temp_directory_path() / "tandem-grasps";
  const scene::Scene base = scene::LoadSceneFile(p.base_scene);
  const std::vector<int> objects = ObjectIndices(base, p);

  grasp::ObjectDatabaseParams dbp;
  dbp.grasp_cache_dir = p.grasp_cache_dir;
  const grasp::ObjectDatabase db = grasp::ObjectDatabase::FromScene(base, dbp);
  const std::vector<ExperimentScene> scenes =
      GenerateExperimentScenes(base, p.scenes, p.seed, p.layout);
  const std::filesystem::path dir = SceneDir(p);
  std::filesystem::create_directories(dir);
  render::RendererParams render_params;
  render_params.platform = p.egl_platform;
  render::RenderThread render(render_params);

  for (size_t k = 0; k < scenes.size() && !cancel.cancelled(); ++k) {
    // Settle in physics; the sensor then shows, and the pick starts from, the settled state.
    const scene::Scene& generated = scenes[k].scene;
    const scene::RobotModel robot = scene::LoadPlacedRobot(generated.robot);
    const std::vector<double> q_home = scene::InitialJointPositions(robot, generated.robot);
    scene::Scene settled = generated;
    {
      sim::SimWorld world(generated, robot, q_home, p.pick.sim);
      world.Settle(3.0);
      world.ApplyToScene(settled);
    }
    ExperimentSceneRecord rec;
    rec.name = scenes[k].name;
    rec.kind = scenes[k].kind;
    rec.file = dir / (rec.name + ".json");
    rec.unsettled = Unsettled(generated, settled);
    std::ofstream(rec.file) << scene::SceneToJson(settled) << "\n";

    // The scene as its file reads back (what `tandem snapshot --scene` would show), seen by
    // the robot's head camera from home; snapshot n's depth noise is seeded base + n.
    const scene::Scene shown = scene::LoadSceneFile(rec.file);
    const sensor::HeadCamera camera(shown, robot, render, p.camera);
    const std::vector<Eigen::Isometry3d> X_WO = ObjectPoses(shown);
    const uint64_t noise_seed = p.seed * 1000 + 100 * k;
    SceneContext c{static_cast<int>(k), rec.name, &shown, &robot, q_home, &db, &p};
    std::vector<std::shared_ptr<const Snapshot>> snaps;
    std::vector<uint64_t> seeds;
    for (int i : objects) {
      const uint64_t n = snaps.size() + 1;
      snaps.push_back(std::make_shared<const Snapshot>(
          camera.Capture(q_home, X_WO, p.depth_noise, noise_seed + n)));
      seeds.push_back(p.seed * 1000003 + 1009 * k + static_cast<uint64_t>(i));
    }
    std::vector<ExperimentTrial> trials =
        RunTrials(c, snaps, objects, seeds, p.jobs, progress, cancel);
    for (auto& t : trials) result.trials.push_back(std::move(t));
    result.scenes.push_back(std::move(rec));
  }
  result.wall_s = SecondsSince(t0);
  return result;
}

}  // namespace tandem::experiment

#include "app/experiment.h"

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
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "app/wire_outcomes.h"
#include "app/workstation.h"
#include "common/stopwatch.h"
#include "grasp/object_database.h"
#include "perception/graph_cut_segmenter.h"
#include "scene/scene_robot.h"
#include "sim/sim_world.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Layouts.

/** A circle around the mesh's vertical axis that holds it at any yaw, and its base. */
struct Footprint {
  double radius_m = 0;
  double height_m = 0;
  double min_z_m = 0;
};

Footprint FootprintOf(const scene::SceneObject& o) {
  Footprint f;
  double max_z = -1e9;
  f.min_z_m = 1e9;
  for (const auto& p : o.mesh->positions) {
    f.radius_m = std::max(f.radius_m, std::hypot(double{p.x()}, double{p.y()}));
    f.min_z_m = std::min(f.min_z_m, double{p.z()});
    max_z = std::max(max_z, double{p.z()});
  }
  f.height_m = max_z - f.min_z_m;
  return f;
}

/** An object's footprint centre in the table frame T. */
struct Spot {
  double x = 0, y = 0, r = 0;
};

bool Clear(const std::vector<Spot>& placed, const Spot& s, double gap_m) {
  for (const Spot& o : placed) {
    if (std::hypot(o.x - s.x, o.y - s.y) < o.r + s.r + gap_m) return false;
  }
  return true;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::vector<int> Shuffled(int n, std::mt19937_64& rng) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % static_cast<uint64_t>(i + 1)]);
  return order;
}

/** Stands object i upright on the table top at (x, y) of T with a yaw about z. */
void PlaceOnTable(scene::Scene& s, int i, const Spot& at, double yaw_rad, const Footprint& f) {
  s.objects[i].X_WO = s.table.X_WT * Eigen::Translation3d(at.x, at.y, -f.min_z_m) *
                      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
}

/** Places one row along T's y at x, neighbours `gap` apart, centred; false if it overflows. */
bool Row(const std::vector<int>& ids, const std::vector<Footprint>& fp, double x, double gap,
         double max_abs_y, std::vector<Spot>& spots) {
  double width = 0;
  for (int i : ids) width += 2 * fp[i].radius_m;
  width += gap * (static_cast<double>(ids.size()) - 1);
  if (width > 2 * max_abs_y) return false;
  double y = -0.5 * width;
  for (int i : ids) {
    spots[i] = {x, y + fp[i].radius_m, fp[i].radius_m};
    y += 2 * fp[i].radius_m + gap;
  }
  return true;
}

bool LayoutClose(const std::vector<Footprint>& fp, const ExperimentLayoutParams& p,
                 std::mt19937_64& rng, std::vector<Spot>& spots) {
  const int n = static_cast<int>(fp.size());
  const std::vector<int> order = Shuffled(n, rng);
  const std::vector<int> front(order.begin(), order.begin() + (n + 1) / 2);
  const std::vector<int> back(order.begin() + (n + 1) / 2, order.end());
  double rf = 0, rb = 0;
  for (int i : front) rf = std::max(rf, fp[i].radius_m);
  for (int i : back) rb = std::max(rb, fp[i].radius_m);
  const double xf = p.min_x_m + 0.04, xb = xf + rf + rb + p.close_gap_m;
  if (xb > p.max_x_m) return false;
  return Row(front, fp, xf, p.close_gap_m, p.max_abs_y_m, spots) &&
         Row(back, fp, xb, p.close_gap_m, p.max_abs_y_m, spots);
}

// The taller half in a front row; each of the others right behind one of them (as seen from
// the robot, which stands on T's -x side), shifted sideways a little, so the front one hides
// part of it from the head camera.
bool LayoutOccluded(const std::vector<Footprint>& fp, const ExperimentLayoutParams& p,
                    std::mt19937_64& rng, std::vector<Spot>& spots) {
  const int n = static_cast<int>(fp.size());
  std::vector<int> by_height = Shuffled(n, rng);
  std::stable_sort(by_height.begin(), by_height.end(),
                   [&](int a, int b) { return fp[a].height_m > fp[b].height_m; });
  const int nf = (n + 1) / 2;
  std::vector<int> front(by_height.begin(), by_height.begin() + nf);
  std::vector<int> back(by_height.begin() + nf, by_height.end());
  for (int attempt = 0; attempt < 200; ++attempt) {
    const std::vector<int> fo = Shuffled(nf, rng), bo = Shuffled(n - nf, rng);
    std::vector<int> row(nf);
    for (int k = 0; k < nf; ++k) row[k] = front[fo[k]];
    double rf = 0;
    for (int i : row) rf = std::max(rf, fp[i].radius_m);
    const double xf = p.min_x_m + 0.04;
    // Front neighbours far enough apart for the back objects between them.
    double gap = 0;
    for (int i : back) gap = std::max(gap, fp[i].radius_m);
    if (!Row(row, fp, xf, gap, p.max_abs_y_m, spots)) gap = p.min_gap_m;
    if (!Row(row, fp, xf, gap, p.max_abs_y_m, spots)) return false;
    std::vector<Spot> placed;
    placed.reserve(n);
    for (int i : row) placed.push_back(spots[i]);
    bool ok = true;
    for (int k = 0; k < n - nf && ok; ++k) {
      const int i = back[bo[k]];
      const Spot& f = spots[row[k % nf]];
      const double shift = Uniform(rng, -0.5, 0.5) * f.r;
      Spot s{f.x + f.r + fp[i].radius_m + p.min_gap_m, f.y + shift, fp[i].radius_m};
      ok =
          s.x <= p.max_x_m && std::abs(s.y) + s.r <= p.max_abs_y_m && Clear(placed, s, p.min_gap_m);
      placed.push_back(s);
      spots[i] = s;
    }
    if (ok) return true;
  }
  return false;
}

bool LayoutRandom(const std::vector<Footprint>& fp, const ExperimentLayoutParams& p,
                  std::mt19937_64& rng, std::vector<Spot>& spots) {
  const int n = static_cast<int>(fp.size());
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::vector<Spot> placed;
    bool ok = true;
    for (int i : Shuffled(n, rng)) {
      const double r = fp[i].radius_m;
      bool found = false;
      for (int t = 0; t < 500 && !found; ++t) {
        const Spot s{Uniform(rng, p.min_x_m, p.max_x_m),
                     Uniform(rng, -p.max_abs_y_m + r, p.max_abs_y_m - r), r};
        if (!Clear(placed, s, p.min_gap_m)) continue;
        placed.push_back(s);
        spots[i] = s;
        found = true;
      }
      ok = ok && found;
      if (!ok) break;
    }
    if (ok) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// One trial.

/** What every trial of one scene shares. */
struct SceneContext {
  int index = 0;
  std::string name;
  const Workstation* ws = nullptr;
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
  const Image<uint8_t> truth =
      TruthOf(snap, c.ws->scene().objects[object].label, &t.selection.truth_px);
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

/** The fitted model's grasps, best first, as explicit grasps, until one lifts. */
void TryGrasps(PickRunner& runner, const grasp::ObjectModel& model, const Eigen::Isometry3d& X_WO,
               int max_executed, bool after_drive, ExperimentTrial& t, Picks& picks) {
  for (size_t i = 0; i < model.grasps.size(); ++i) {
    const auto& g = model.grasps[i];
    PickRequest request;
    request.object = t.object;
    request.X_WG = X_WO * g.X_OG;
    request.opening_m = g.pregrasp_opening_m;
    PickOutcome o = runner.Run(request);
    ++t.grasps_planned;
    // Both stages are planned before anything moves: a pre-grasp that ran means the arm moved.
    const bool executed = !o.stages.empty() && o.stages.front().status == "done";
    if (executed) ++t.grasps_executed;
    t.attempts.push_back({static_cast<int>(i), g.kind, o.status, executed, after_drive, o.wall_s});
    t.minor_collisions += static_cast<int>(o.minor_collisions.size());
    t.major_collisions += static_cast<int>(o.major_collisions.size());
    picks.last = o;
    if (executed) picks.last_executed = o;
    if (o.lifted || o.status == "cancelled") break;
    if (executed && t.grasps_executed >= max_executed) break;
  }
}

/**
 * Picks with the fitted model's grasps in a fresh world; when the arm reaches none of them
 * from where the base stands, the base drives (PickRunner::Drive) and they are tried again.
 */
void Pick(const SceneContext& c, const grasp::ObjectModel& model, const Eigen::Isometry3d& X_WO,
          ExperimentTrial& t) {
  const ExperimentParams& p = *c.params;
  const auto t0 = Clock::now();
  PickRunnerParams rp = p.pick;
  rp.grasp_cache_dir = p.grasp_cache_dir.string();
  PickRunner runner(c.ws->scene(), c.ws->robot(), c.q_home, rp);
  Picks picks;
  TryGrasps(runner, model, X_WO, p.max_executed_grasps, false, t, picks);
  std::string drive_reason;
  if (picks.last && !picks.last_executed && p.drive_if_needed) {
    DriveRequest drive;
    drive.reach_object = t.object;
    const DriveOutcome d = runner.Drive(drive);
    t.drive_status = d.status;
    t.drive_distance_m = d.distance_m;
    drive_reason = d.reason;
    if (d.success()) TryGrasps(runner, model, X_WO, p.max_executed_grasps, true, t, picks);
  }
  t.pick_wall_s = SecondsSince(t0);
  if (!picks.last) {
    t.status = "no_grasps";
    t.reason = "model '" + model.name + "' has no grasps";
    return;
  }
  const PickOutcome& o = picks.last_executed ? *picks.last_executed : *picks.last;
  t.lifted = o.lifted;
  t.placed = o.placed;
  t.pick = o;
  if (!picks.last_executed) {
    t.status = "unreachable";
    t.reason = "none of " + std::to_string(t.grasps_planned) +
               " fitted grasps could be planned; the last: " + o.reason;
    if (!t.drive_status.empty()) t.reason += "; drive: " + t.drive_status + " " + drive_reason;
    return;
  }
  // A later stage that could not be planned is a planning failure of this pick, not an
  // object out of reach.
  t.status = o.status == "unreachable" ? "planning_failed" : o.status;
  t.reason = o.reason;
}

ExperimentTrial RunTrial(const SceneContext& c, const Snapshot& snap, int object, uint64_t seed) {
  const auto t0 = Clock::now();
  const scene::SceneObject& obj = c.ws->scene().objects[object];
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
  Pick(c, model, fit.best.X_WO, t);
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

const char* LayoutKindName(LayoutKind kind) {
  switch (kind) {
    case LayoutKind::kDefault:
      return "default";
    case LayoutKind::kClose:
      return "close";
    case LayoutKind::kOccluded:
      return "occluded";
    case LayoutKind::kRandom:
      return "random";
  }
  return "?";
}

std::vector<ExperimentScene> GenerateExperimentScenes(const scene::Scene& base, int count,
                                                      uint64_t seed,
                                                      const ExperimentLayoutParams& params) {
  if (count < 1 || count > 100)
    throw std::invalid_argument("scenes: " + std::to_string(count) + " is out of range [1, 100]");
  if (!(params.min_x_m < params.max_x_m) || !(params.max_abs_y_m > 0))
    throw std::invalid_argument("ExperimentLayoutParams: min_x_m < max_x_m and max_abs_y_m > 0");
  std::vector<Footprint> fp;
  for (const auto& o : base.objects) fp.push_back(FootprintOf(o));
  std::vector<ExperimentScene> out;
  constexpr LayoutKind kCycle[3] = {LayoutKind::kClose, LayoutKind::kOccluded, LayoutKind::kRandom};
  for (int k = 0; k < count; ++k) {
    ExperimentScene s;
    s.kind = k == 0 ? LayoutKind::kDefault : kCycle[(k - 1) % 3];
    s.name = "s" + std::to_string(k + 1) + "-" + LayoutKindName(s.kind);
    s.scene = base;
    s.scene.name = s.name;
    s.scene.source.clear();
    if (s.kind != LayoutKind::kDefault) {
      std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(k));
      std::vector<Spot> spots(fp.size());
      const bool ok = s.kind == LayoutKind::kClose      ? LayoutClose(fp, params, rng, spots)
                      : s.kind == LayoutKind::kOccluded ? LayoutOccluded(fp, params, rng, spots)
                                                        : LayoutRandom(fp, params, rng, spots);
      if (!ok) {
        throw std::invalid_argument(std::string("layout '") + LayoutKindName(s.kind) + "': the " +
                                    std::to_string(fp.size()) +
                                    " objects do not fit the band (ExperimentLayoutParams)");
      }
      for (size_t i = 0; i < fp.size(); ++i)
        PlaceOnTable(s.scene, static_cast<int>(i), spots[i], Uniform(rng, -M_PI, M_PI), fp[i]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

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

  grasp::ObjectDatabaseParams dbp;
  dbp.grasp_cache_dir = p.grasp_cache_dir;
  const grasp::ObjectDatabase db = grasp::ObjectDatabase::FromScene(base, dbp);
  const std::vector<ExperimentScene> scenes =
      GenerateExperimentScenes(base, p.scenes, p.seed, p.layout);
  const std::filesystem::path dir = SceneDir(p);
  std::filesystem::create_directories(dir);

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

    WorkstationParams wp;
    wp.scene_path = rec.file;
    wp.camera = p.camera;
    wp.seed = p.seed * 1000 + 100 * k;
    wp.egl_platform = p.egl_platform;
    Workstation ws(wp);
    SceneContext c{static_cast<int>(k), rec.name, &ws, q_home, &db, &p};
    std::vector<std::shared_ptr<const Snapshot>> snaps;
    std::vector<uint64_t> seeds;
    for (int i : objects) {
      snaps.push_back(ws.TakeSnapshot(p.depth_noise, std::nullopt));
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

// ---------------------------------------------------------------------------------------------
// Report.

namespace {

std::string Cell(const ExperimentTrial& t) {
  if (t.lifted) return t.placed ? "ok" : "ok*";
  if (t.status == "unreachable") return "unreach";
  if (t.status == "no_fit") return "no_fit";
  if (t.status == "not_visible") return "hidden";
  if (t.status == "grasp_failed") return "slip";
  if (t.status == "planning_failed") return "plan";
  return t.status.substr(0, 7);
}

std::string Percent(int k, int n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d/%d %3.0f%%", k, n, n ? 100.0 * k / n : 0.0);
  return buf;
}

struct Tally {
  int n = 0, lifted = 0, placed = 0, unreachable = 0, no_fit = 0, hidden = 0, wrong_model = 0;
  int drove = 0;
  int strokes = 0, reached = 0;
  double iou_rect = 0, iou = 0, segment_ms = 0, fit_ms = 0, pick_s = 0;
  void Add(const ExperimentTrial& t) {
    ++n;
    lifted += t.lifted;
    placed += t.placed;
    unreachable += t.status == "unreachable";
    drove += t.drive_status == "done";
    no_fit += t.status == "no_fit";
    hidden += t.status == "not_visible";
    wrong_model += t.fit_status == "ok" && !t.model_correct;
    strokes += t.selection.strokes;
    reached += t.selection.reached;
    iou_rect += t.selection.iou_trace.empty() ? 0.0 : t.selection.iou_trace.front();
    iou += t.selection.iou;
    segment_ms += t.selection.segment_ms;
    fit_ms += t.fit_ms;
    pick_s += t.pick_wall_s;
  }
  json ToJson() const {
    const double d = n ? n : 1;
    return {{"trials", n},
            {"lifted", lifted},
            {"success_rate", n ? static_cast<double>(lifted) / n : 0.0},
            {"placed", placed},
            {"unreachable", unreachable},
            {"drove", drove},
            {"no_fit", no_fit},
            {"not_visible", hidden},
            {"wrong_model", wrong_model},
            {"strokes_mean", strokes / d},
            {"iou_reached", reached},
            {"iou_rect_mean", iou_rect / d},
            {"iou_mean", iou / d},
            {"segment_ms_mean", segment_ms / d},
            {"fit_ms_mean", fit_ms / d},
            {"pick_wall_s_mean", pick_s / d}};
  }
};

std::vector<std::string> ObjectOrder(const ExperimentResult& r) {
  std::vector<std::string> names;
  for (const auto& t : r.trials)
    if (std::find(names.begin(), names.end(), t.object) == names.end()) names.push_back(t.object);
  return names;
}

}  // namespace

std::string ExperimentTables(const ExperimentResult& r) {
  std::string s;
  char line[512];
  const std::vector<std::string> objects = ObjectOrder(r);
  std::map<std::string, Tally> by_object, by_scene;
  Tally all;
  for (const auto& t : r.trials) {
    by_object[t.object].Add(t);
    by_scene[t.scene].Add(t);
    all.Add(t);
  }
  s += "Pick success per object (paper 000 Fig. 6 top: the object lifted >= 5 cm in both "
       "fingers, judged by physics)\n";
  std::snprintf(line, sizeof line, "%-15s", "object");
  s += line;
  for (const auto& sc : r.scenes) {
    std::snprintf(line, sizeof line, " %-11s", sc.name.c_str());
    s += line;
  }
  s += " | success\n";
  for (const auto& name : objects) {
    std::snprintf(line, sizeof line, "%-15s", name.c_str());
    s += line;
    for (const auto& sc : r.scenes) {
      std::string cell = "-";
      for (const auto& t : r.trials)
        if (t.object == name && t.scene == sc.name) cell = Cell(t);
      std::snprintf(line, sizeof line, " %-11s", cell.c_str());
      s += line;
    }
    const Tally& ta = by_object[name];
    s += " | " + Percent(ta.lifted, ta.n) + "\n";
  }
  s += "cells: ok = lifted and placed back, ok* = lifted, not placed within 3 cm; unreach = no "
       "fitted grasp reachable (after driving the base, unless --no-drive); slip = executed, lift "
       "failed; "
       "no_fit; hidden\n\n";

  s += "Pick success per scene (Fig. 6 bottom)\n";
  std::snprintf(line, sizeof line, "%-13s %-12s %7s %7s %7s %7s %7s %9s\n", "scene", "lifted",
                "placed", "drove", "unreach", "no_fit", "wrong_m", "unsettled");
  s += line;
  for (const auto& sc : r.scenes) {
    const Tally& ta = by_scene[sc.name];
    std::snprintf(line, sizeof line, "%-13s %-12s %7d %7d %7d %7d %7d %9zu\n", sc.name.c_str(),
                  Percent(ta.lifted, ta.n).c_str(), ta.placed, ta.drove, ta.unreachable, ta.no_fit,
                  ta.wrong_model, sc.unsettled.size());
    s += line;
  }
  std::snprintf(line, sizeof line, "%-13s %-12s %7d %7d %7d %7d %7d\n\n", "all",
                Percent(all.lifted, all.n).c_str(), all.placed, all.drove, all.unreachable,
                all.no_fit, all.wrong_model);
  s += line;

  s += "Selection effort (simulated operator: rectangle + strokes until IoU >= " +
       std::to_string(r.params.operator_params.target_iou).substr(0, 4) + " or " +
       std::to_string(r.params.operator_params.max_strokes) +
       " strokes; machine time only, no human time is modelled)\n";
  std::snprintf(line, sizeof line, "%-15s %8s %9s %9s %8s %10s %8s %8s\n", "object", "strokes",
                "IoU rect", "IoU end", "reached", "segment ms", "fit ms", "model ok");
  s += line;
  auto effort_row = [&](const std::string& name, const Tally& ta) {
    const double d = ta.n ? ta.n : 1;
    std::snprintf(line, sizeof line, "%-15s %8.2f %9.3f %9.3f %8s %10.0f %8.0f %8d\n", name.c_str(),
                  ta.strokes / d, ta.iou_rect / d, ta.iou / d,
                  (std::to_string(ta.reached) + "/" + std::to_string(ta.n)).c_str(),
                  ta.segment_ms / d, ta.fit_ms / d, ta.n - ta.wrong_model - ta.no_fit - ta.hidden);
    s += line;
  };
  for (const auto& name : objects) effort_row(name, by_object[name]);
  effort_row("all", all);
  std::snprintf(line, sizeof line, "\n%zu trials in %zu scenes, %.0f s wall\n", r.trials.size(),
                r.scenes.size(), r.wall_s);
  s += line;
  return s;
}

std::string ExperimentToJson(const ExperimentResult& r) {
  const ExperimentParams& p = r.params;
  json j;
  j["params"] = {
      {"base_scene", p.base_scene.string()},
      {"scenes", p.scenes},
      {"seed", p.seed},
      {"objects", p.objects},
      {"mode", p.mode == perception::SegmentationMode::kColor   ? "color"
               : p.mode == perception::SegmentationMode::kRange ? "range"
                                                                : "color+range"},
      {"operator",
       {{"box_margin_px", p.operator_params.box_margin_px},
        {"box_jitter_px", p.operator_params.box_jitter_px},
        {"stroke_radius_px", p.operator_params.stroke_radius_px},
        {"target_iou", p.operator_params.target_iou},
        {"max_strokes", p.operator_params.max_strokes}}},
      {"camera", {{"width", p.camera.intrinsics.width}, {"height", p.camera.intrinsics.height}}},
      {"depth_noise", p.depth_noise},
      {"max_executed_grasps", p.max_executed_grasps},
      {"jobs", p.jobs}};
  json scenes = json::array();
  for (const auto& sc : r.scenes)
    scenes.push_back({{"name", sc.name},
                      {"layout", LayoutKindName(sc.kind)},
                      {"file", sc.file.string()},
                      {"unsettled", sc.unsettled}});
  j["scenes"] = scenes;
  json trials = json::array();
  std::map<std::string, Tally> by_object, by_scene;
  Tally all;
  for (const auto& t : r.trials) {
    by_object[t.object].Add(t);
    by_scene[t.scene].Add(t);
    all.Add(t);
    const auto& e = t.selection;
    json tj = {{"scene", t.scene},
               {"object", t.object},
               {"visible", t.visible},
               {"selection",
                {{"rect", {e.rect.x, e.rect.y, e.rect.width, e.rect.height}},
                 {"strokes", e.strokes},
                 {"iou_trace", e.iou_trace},
                 {"iou", e.iou},
                 {"reached", e.reached},
                 {"status", e.status},
                 {"truth_px", e.truth_px},
                 {"segment_ms", e.segment_ms}}},
               {"fit",
                {{"status", t.fit_status},
                 {"model", t.fit_model},
                 {"model_correct", t.model_correct},
                 {"fitness", t.fitness},
                 {"position_error_m", t.position_error_m},
                 {"ms", t.fit_ms}}},
               {"status", t.status},
               {"success", t.lifted},
               {"lifted", t.lifted},
               {"placed", t.placed},
               {"grasps_planned", t.grasps_planned},
               {"drive", t.drive_status.empty() ? json(nullptr)
                                                : json{{"status", t.drive_status},
                                                       {"distance_m", t.drive_distance_m}}},
               {"grasps_executed", t.grasps_executed},
               {"collisions", {{"minor", t.minor_collisions}, {"major", t.major_collisions}}},
               {"reason", t.reason},
               {"pick_wall_s", t.pick_wall_s},
               {"wall_s", t.wall_s}};
    json attempts = json::array();
    for (const auto& a : t.attempts)
      attempts.push_back({{"grasp", a.grasp},
                          {"kind", a.kind},
                          {"status", a.status},
                          {"executed", a.executed},
                          {"after_drive", a.after_drive},
                          {"wall_s", a.wall_s}});
    tj["attempts"] = attempts;
    tj["pick"] = t.pick ? PickOutcomeJson(*t.pick) : json(nullptr);
    trials.push_back(std::move(tj));
  }
  j["trials"] = trials;
  json per_object = json::object(), per_scene = json::object();
  for (const auto& [k, v] : by_object) per_object[k] = v.ToJson();
  for (const auto& [k, v] : by_scene) per_scene[k] = v.ToJson();
  j["per_object"] = per_object;
  j["per_scene"] = per_scene;
  j["all"] = all.ToJson();
  j["wall_s"] = r.wall_s;
  return j.dump(2);
}

}  // namespace tandem::app

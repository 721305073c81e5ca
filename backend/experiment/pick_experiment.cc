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
      request.object = t.object;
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
    if (tw.world) {
      drive.reach_perceived = tw.id;
    } else {
      drive.reach_object = t.object;
    }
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

// `tandem select`: segment an object in a frame (as `tandem segment`), fit an object model to
// its 3D points and print the model, its pose and its grasps in the world (paper 000, sec. IV).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/segment_inputs.h"
#include "app/select_plan.h"
#include "app/selection_fitter.h"
#include "app/selection_wire.h"
#include "common/image_io.h"
#include "common/stopwatch.h"
#include "perception/graph_cut_segmenter.h"
#include "scene/world.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {{"xyz", {p.x(), p.y(), p.z()}}, {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

grasp::ObjectDatabase LoadDatabase(const CliArgs& args) {
  grasp::ObjectDatabaseParams params;
  params.grasp_cache_dir = args.GetOr(
      "grasp-cache", (std::filesystem::temp_directory_path() / "tandem-grasps").string());
  if (auto models = args.Get("models")) {
    if (args.Has("scene")) throw UsageError("give --scene FILE or --models LIST, not both");
    const auto entries = SplitList(*models);
    if (entries.empty()) throw UsageError("--models: an empty list");
    try {
      return grasp::ObjectDatabase::FromEntries(entries, params);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--models: ") + e.what());
    }
  }
  const std::filesystem::path scene_path =
      args.Has("scene") ? std::filesystem::path(*args.Get("scene")) : scene::DefaultScenePath();
  const scene::Scene scene = scene::LoadSceneFile(scene_path);
  if (scene.objects.empty())
    throw std::runtime_error(scene_path.string() + ": the scene has no objects to fit");
  return grasp::ObjectDatabase::FromScene(scene, params);
}

// The mask: from --mask, or segmented from the rectangle and strokes.
Image<uint8_t> MaskOf(const CliArgs& args, const SegmentInputs& in, json* segmentation) {
  if (auto path = args.Get("mask")) {
    const Image<uint8_t> png = DecodePng(ReadFileBytes(*path));
    Image<uint8_t> mask(png.width(), png.height(), 1);
    for (int v = 0; v < png.height(); ++v)
      for (int u = 0; u < png.width(); ++u) mask.at(u, v) = png.at(u, v, 0);
    if (mask.width() != in.frame.color.width() || mask.height() != in.frame.color.height())
      throw UsageError("--mask: " + std::to_string(mask.width()) + "x" +
                       std::to_string(mask.height()) + " but the frame is " +
                       std::to_string(in.frame.color.width()) + "x" +
                       std::to_string(in.frame.color.height()));
    *segmentation = {{"source", "mask"}};
    return mask;
  }
  const perception::SegmentationResult r =
      perception::SegmentImage(in.frame.color, in.frame.depth_m, in.request);
  if (r.status == perception::SegmentationStatus::kNoBackground) {
    throw std::runtime_error(
        "--rect covers the whole image and no \"bg\" stroke marks "
        "background (status no_background); leave a margin of 1 px");
  }
  int64_t area = 0;
  for (uint8_t m : r.mask.vector()) area += m != 0;
  *segmentation = {{"source", "graph_cut"},
                   {"status", StatusName(r.status)},
                   {"mode", ModeName(in.request.mode)},
                   {"rect", RectJson(in.request.rect)},
                   {"area_px", area},
                   {"ms", r.stats.total_ms}};
  return r.mask;
}

// The selection's grasps in W (at most max_grasps), with the model's grasp kinds.
json GraspsJson(const SelectionFit& sel, const grasp::ObjectModel* model, int max_grasps) {
  json grasps = json::array();
  for (size_t i = 0; i < sel.grasps.size() && static_cast<int>(i) < max_grasps; ++i) {
    const SelectionGrasp& g = sel.grasps[i];
    json j = {{"pose", PoseJson(g.X_WG)},
              {"approach", {g.approach_W.x(), g.approach_W.y(), g.approach_W.z()}},
              {"width_m", g.width_m},
              {"score", g.score}};
    if (model != nullptr) j["kind"] = model->grasps[i].kind;
    grasps.push_back(j);
  }
  return grasps;
}

// Every model's score, best first.
json CandidatesJson(const perception::ObjectFit& fit) {
  json candidates = json::array();
  for (const auto& s : fit.scores)
    candidates.push_back({{"model", s.model},
                          {"fitness", s.fitness},
                          {"inlier_fraction", s.inlier_fraction},
                          {"coverage", s.coverage}});
  return candidates;
}

// The command's output without its timing: the fit, the segmentation, candidates and grasps.
json SelectionJson(const perception::ObjectFit& fit, const SelectionFit& sel,
                   const grasp::ObjectDatabase& db, const json& segmentation, int max_grasps) {
  const grasp::ObjectModel* model = fit.model_index >= 0 ? &db.models()[fit.model_index] : nullptr;
  json out = {{"status", sel.status},
              {"model", sel.model},
              {"fitness", fit.best.fitness},
              {"inlier_fraction", fit.best.inlier_fraction},
              {"coverage", fit.best.coverage},
              {"rms_m", fit.best.rms_m},
              {"mask_points", fit.mask_points},
              {"used_points", fit.used_points},
              {"support_found", fit.support_found},
              {"segmentation", segmentation},
              {"candidates", CandidatesJson(fit)},
              {"grasps", GraspsJson(sel, model, max_grasps)},
              {"grasp_count", sel.grasps.size()}};
  if (!sel.message.empty()) out["message"] = sel.message;
  if (sel.status == "ok") {
    out["pose"] = PoseJson(sel.X_WO);
    out["symmetry"] = perception::SymmetryName(db.point_models()[fit.model_index].symmetry);
  } else {
    out["pose"] = nullptr;
  }
  return out;
}

// --robot-pose x,y,z,yaw (m, rad).
std::optional<ArmPose> ParseArmPose(const CliArgs& args) {
  const auto text = args.Get("robot-pose");
  if (!text) return std::nullopt;
  std::vector<double> v;
  std::stringstream ss(*text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError("--robot-pose: '" + item + "' is not a number (x,y,z,yaw in m and rad)");
    }
  }
  if (v.size() != 4 || !std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); }))
    throw UsageError("--robot-pose: give four finite numbers x,y,z,yaw (m, rad)");
  return ArmPose{v[0], v[1], v[2], v[3]};
}

}  // namespace

int RunSelect(const std::vector<std::string>& argv) {
  const auto t0 = Clock::now();
  CliArgs args;
  AddSegmentOptions(args);
  args.Option("mask").Option("scene").Option("models").Option("grasp-cache").Option("max-grasps");
  args.Flag("plan").Option("robot-pose");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (!args.Has("rect") && !args.Has("mask"))
    throw UsageError("--rect x,y,width,height (or --mask MASK.png) is required");
  const int max_grasps = args.GetInt("max-grasps", 1000, 0, 100000);

  // With --mask the rectangle (and strokes) are not needed.
  SegmentInputs in = LoadSegmentInputs(args, /*rect_required=*/!args.Has("mask"));
  if (in.frame.depth_m.empty() || in.frame.cloud_C.points.empty())
    throw UsageError(
        "select needs 3D points: give --snapshot DIR, --cloud PCD or "
        "--depth with --intrinsics");
  const bool plan = args.Has("plan");
  if (args.Has("robot-pose") && !plan) throw UsageError("--robot-pose needs --plan");
  const std::optional<ArmPose> arm = ParseArmPose(args);
  if (plan && in.frame.X_WC.isApprox(Eigen::Isometry3d::Identity())) {
    // A frame without a world (a PCD): levelled on its dominant plane.
    const auto X_WC = LevelledCamera(in.frame);
    if (!X_WC) {
      throw std::runtime_error(
          "--plan: the frame has no support plane (no plane of 2000 points within 1 cm): "
          "nothing to stand the object on or plan over");
    }
    in.frame.X_WC = *X_WC;
  }
  const double load_ms = MsSince(t0);

  auto t1 = Clock::now();
  const grasp::ObjectDatabase db = LoadDatabase(args);
  const double db_ms = MsSince(t1);

  t1 = Clock::now();
  json segmentation;
  const Image<uint8_t> mask = MaskOf(args, in, &segmentation);
  const double segment_ms = MsSince(t1);

  const perception::ObjectFit fit = perception::FitObject(in.frame, mask, db.point_models());
  const SelectionFit sel = ToSelectionFit(fit, db);

  json out = SelectionJson(fit, sel, db, segmentation, max_grasps);
  if (plan) {
    if (sel.status != "ok") {
      std::cout << out.dump(2) << std::endl;
      throw std::runtime_error("--plan: no model fits the selection (" + sel.message + ")");
    }
    out["plan"] = PlanSelectedGrasp(in.frame, fit, db, arm);
  }
  out["timing_ms"] = {{"load", load_ms},
                      {"database", db_ms},
                      {"segment", segment_ms},
                      {"fit",
                       {{"points", fit.timing.points_ms},
                        {"support", fit.timing.support_ms},
                        {"clean", fit.timing.clean_ms},
                        {"match", fit.timing.match_ms},
                        {"total", fit.timing.total_ms}}},
                      {"total", MsSince(t0)}};
  std::cout << out.dump(2) << std::endl;
  return kExitOk;
}

}  // namespace tandem::app

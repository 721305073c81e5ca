#include "app/wire_experiment.h"

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "app/wire_outcomes.h"

namespace tandem::app {
namespace {

using experiment::ExperimentParams;
using experiment::ExperimentResult;
using experiment::ExperimentTally;
using experiment::ExperimentTrial;
using experiment::LayoutKindName;
using nlohmann::json;

/** A tally's counts and means. */
json TallyJson(const ExperimentTally& t) {
  const double d = t.n ? t.n : 1;
  return {{"trials", t.n},
          {"lifted", t.lifted},
          {"success_rate", t.n ? static_cast<double>(t.lifted) / t.n : 0.0},
          {"placed", t.placed},
          {"unreachable", t.unreachable},
          {"drove", t.drove},
          {"no_fit", t.no_fit},
          {"not_visible", t.hidden},
          {"wrong_model", t.wrong_model},
          {"strokes_mean", t.strokes / d},
          {"iou_reached", t.reached},
          {"iou_rect_mean", t.iou_rect / d},
          {"iou_mean", t.iou / d},
          {"segment_ms_mean", t.segment_ms / d},
          {"fit_ms_mean", t.fit_ms / d},
          {"pick_wall_s_mean", t.pick_s / d}};
}

/** The protocol's parameters, as run. */
json ParamsJson(const ExperimentParams& p) {
  return {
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
}

/** One trial: its selection, fit, pick and attempts. */
json TrialJson(const ExperimentTrial& t) {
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
             {"drive", !t.drive_status ? json(nullptr)
                                       : json{{"status", task::StatusName(*t.drive_status)},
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
                        {"status", task::StatusName(a.status)},
                        {"executed", a.executed},
                        {"after_drive", a.after_drive},
                        {"wall_s", a.wall_s}});
  tj["attempts"] = attempts;
  tj["pick"] = t.pick ? PickOutcomeJson(*t.pick) : json(nullptr);
  return tj;
}

}  // namespace

std::string ExperimentToJson(const ExperimentResult& r) {
  json j;
  j["params"] = ParamsJson(r.params);
  json scenes = json::array();
  for (const auto& sc : r.scenes)
    scenes.push_back({{"name", sc.name},
                      {"layout", LayoutKindName(sc.kind)},
                      {"file", sc.file.string()},
                      {"unsettled", sc.unsettled}});
  j["scenes"] = scenes;
  json trials = json::array();
  for (const auto& t : r.trials) trials.push_back(TrialJson(t));
  j["trials"] = trials;
  const auto [by_object, by_scene, all] = experiment::TallyTrials(r);
  json per_object = json::object(), per_scene = json::object();
  for (const auto& [k, v] : by_object) per_object[k] = TallyJson(v);
  for (const auto& [k, v] : by_scene) per_scene[k] = TallyJson(v);
  j["per_object"] = per_object;
  j["per_scene"] = per_scene;
  j["all"] = TallyJson(all);
  j["wall_s"] = r.wall_s;
  return j.dump(2);
}

std::string GraspTrialsToJson(const experiment::GraspTrialsResult& r) {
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
                      {"target_source", t.target_source},
                      {"success", t.success},
                      {"outcome", CompliantOutcomeJson(t.outcome)}});
  }
  j["trials"] = trials;
  return j.dump(2);
}

}  // namespace tandem::app

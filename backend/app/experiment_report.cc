// The experiment's report: Fig. 6's tables (pick success per object and per scene, selection
// effort) and the whole run as JSON (parameters, scenes, every trial with its pick outcome).
#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "app/experiment.h"
#include "app/wire_outcomes.h"

namespace tandem::app {
namespace {

using nlohmann::json;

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
             {"drive", t.drive_status.empty()
                           ? json(nullptr)
                           : json{{"status", t.drive_status}, {"distance_m", t.drive_distance_m}}},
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
  return tj;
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
  std::map<std::string, Tally> by_object, by_scene;
  Tally all;
  for (const auto& t : r.trials) {
    by_object[t.object].Add(t);
    by_scene[t.scene].Add(t);
    all.Add(t);
    trials.push_back(TrialJson(t));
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

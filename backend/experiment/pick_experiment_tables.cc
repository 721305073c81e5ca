// The experiment's report as text: Fig. 6's tables (pick success per object and per scene,
// selection effort). The JSON document is app's (app/wire_experiment.cc).
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "experiment/pick_experiment.h"

namespace tandem::experiment {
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

}  // namespace

void ExperimentTally::Add(const ExperimentTrial& t) {
  ++n;
  lifted += t.lifted;
  placed += t.placed;
  unreachable += t.status == "unreachable";
  drove += t.drive_status == task::DriveStatus::kDone;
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

std::vector<std::string> ObjectOrder(const ExperimentResult& r) {
  std::vector<std::string> names;
  for (const auto& t : r.trials)
    if (std::find(names.begin(), names.end(), t.object) == names.end()) names.push_back(t.object);
  return names;
}

ExperimentTallies TallyTrials(const ExperimentResult& r) {
  ExperimentTallies t;
  for (const auto& trial : r.trials) {
    t.by_object[trial.object].Add(trial);
    t.by_scene[trial.scene].Add(trial);
    t.all.Add(trial);
  }
  return t;
}

std::string ExperimentTables(const ExperimentResult& r) {
  std::string s;
  char line[512];
  const std::vector<std::string> objects = ObjectOrder(r);
  auto [by_object, by_scene, all] = TallyTrials(r);  // operator[] below
  s += r.params.plan_on_truth
           ? "Planned on the simulator's truth (--plan-on-truth): not a perception-only figure.\n"
           : "Planned on perception only: the snapshot's world model (support, the fit, the rest "
             "as occupied voxels); physics judges.\n";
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
    const ExperimentTally& ta = by_object[name];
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
    const ExperimentTally& ta = by_scene[sc.name];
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
  auto effort_row = [&](const std::string& name, const ExperimentTally& ta) {
    const double d = ta.n ? ta.n : 1;
    std::snprintf(line, sizeof line, "%-15s %8.2f %9.3f %9.3f %8s %10.0f %8.0f %8d\n", name.c_str(),
                  ta.strokes / d, ta.iou_rect / d, ta.iou / d,
                  (std::to_string(ta.reached) + "/" + std::to_string(ta.n)).c_str(),
                  ta.segment_ms / d, ta.fit_ms / d, ta.n - ta.wrong_model - ta.no_fit - ta.hidden);
    s += line;
  };
  for (const auto& name : objects) effort_row(name, by_object[name]);
  effort_row("all", all);
  s += "\nEvery miss (not lifted), with its cause\n";
  int misses = 0;
  for (const auto& t : r.trials) {
    if (t.lifted) continue;
    ++misses;
    std::snprintf(line, sizeof line, "%-13s %-15s %-15s ", t.scene.c_str(), t.object.c_str(),
                  t.status.c_str());
    s += line + t.reason.substr(0, 300) + "\n";
  }
  if (misses == 0) s += "(none)\n";
  std::snprintf(line, sizeof line, "\n%zu trials in %zu scenes, %.0f s wall\n", r.trials.size(),
                r.scenes.size(), r.wall_s);
  s += line;
  return s;
}

}  // namespace tandem::experiment

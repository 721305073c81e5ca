// `tandem grasp-trials`: paper 001's grasp repeatability experiment (experiment/grasp_trials.h)
// from the command line: a table of the trials and the JSON document.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/wire_experiment.h"
#include "experiment/grasp_trials.h"
#include "scene/natural_objects.h"

namespace tandem::app {

using experiment::GraspTrialsParams;
using experiment::GraspTrialsResult;
using experiment::RunGraspTrials;

const char* const kGraspTrialsUsage =
    "tandem grasp-trials [--scene FILE (arm_table.json)] [--objects URI,URI...] [--grasps N (5)]\n"
    "                    [--seed S (1)] [--error-min-m M (0.01)] [--error-max-m M (0.02)]\n"
    "                    [--axis-error-deg D (5)] [--table-top-m H (0.60)] [--no-error]\n"
    "                    [--oracle] [--json FILE]\n"
    "Paper 001's grasp repeatability experiment in physics: each natural object (default 3\n"
    "rocks, a brick, a piece of wood) is set at one fixed pose on the fixed arm's table and\n"
    "grasped N times with the compliant grasp (guarded move, closing in compliance with the\n"
    "wrist force, lift), carried to the bin and dropped; the object is reset to the same pose\n"
    "before each grasp. The target comes from perception, as the page's facet grasp: the\n"
    "arm's camera takes a snapshot (Kinect noise), facets are detected, and the simulated\n"
    "operator picks the facet lying most on the object (its COG, principal axis, top height\n"
    "and the frame's support plane); then the same with an injected error (position offset\n"
    "in [min, max] m in a random direction, axis turned by +-D degrees; from --seed).\n"
    "--oracle: the target from the object's true pose instead (ground truth, printed as\n"
    "such; not comparable with the paper's perception). Success = lifted and in the bin. Prints a "
    "table and the JSON (also to --json). Exit 0 when it ran, 2 for bad\n"
    "options.";

int RunGraspTrialsCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene").Option("objects").Option("grasps").Option("seed").Option("error-min-m");
  args.Option("error-max-m").Option("axis-error-deg").Option("table-top-m").Option("json");
  args.Flag("no-error").Flag("oracle");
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
  p.oracle = args.Has("oracle");
  const GraspTrialsResult r = RunGraspTrials(p);
  std::printf("%-10s %-5s %-6s %-9s %-8s %-14s %-7s %s\n", "object", "trial", "error", "offset_cm",
              "axis_deg", "status", "in_bin", "reason");
  for (const auto& t : r.trials) {
    std::printf("%-10s %-5d %-6s %-9.2f %-8.1f %-14s %-7s %s\n", t.object.c_str(), t.trial,
                t.with_error ? "yes" : "no", 100 * t.position_error_m,
                t.axis_error_rad * 180 / M_PI, task::StatusName(t.outcome.status),
                t.outcome.in_bin ? "yes" : "no", t.outcome.reason.c_str());
  }
  if (p.oracle) {
    std::printf(
        "target from the object's true pose (--oracle, ground truth; not comparable with the\n"
        "paper's figure, which came from perception): %d / %d grasps lifted and dropped in "
        "the bin\n",
        r.exact_successes, r.exact_trials);
  } else {
    std::printf(
        "target from perception (a facet of the arm camera's snapshot, the operator's pick):\n"
        "%d / %d grasps lifted and dropped in the bin (paper 001: 24 / 25, from perception)\n",
        r.exact_successes, r.exact_trials);
  }
  if (p.with_error) {
    std::printf("with %.0f-%.0f cm / %.0f deg error added: %d / %d\n", 100 * p.error_min_m,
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

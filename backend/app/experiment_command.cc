// `tandem experiment`: paper 000's experiment protocol (sec. VI-B, Fig. 6) in simulation.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/wire_experiment.h"
#include "experiment/pick_experiment.h"

namespace tandem::app {

using experiment::ExperimentParams;
using experiment::ExperimentResult;
using experiment::ExperimentTables;
using experiment::ExperimentTrial;
using experiment::RunExperiment;

const char* const kExperimentUsage =
    "tandem experiment [--scenes N (3)] [--seed S (1)] [--objects NAME,NAME...] [--json FILE]\n"
    "                  [--scene FILE] [--scene-dir DIR] [--jobs N (2)] [--grasp-cache DIR]\n"
    "                  [--mode color|range|color+range] [--no-noise] [--no-drive]\n"
    "                  [--plan-on-truth]\n"
    "Paper 000's experiment in simulation: N scenes of the base scene's objects (default\n"
    "scene; scene 1 as it is, then close rows, partly occluded rows and random layouts in\n"
    "turn, drawn from --seed). For each scene and object: a head-camera snapshot of the\n"
    "settled scene, a simulated operator's selection (rectangle from the label image's box\n"
    "with +-3 px jitter, then fg/bg strokes at the largest error region until IoU >= 0.9 or 5\n"
    "strokes), the model fit, and the fitted model's grasps picked in a fresh physics world\n"
    "(when the arm reaches none of them, the base drives to the object first; --no-drive:\n"
    "such objects are reported unreachable). The robot plans only on what it perceived: the\n"
    "snapshot's world model (support plane, the fit, everything else as occupied voxels);\n"
    "physics judges. --plan-on-truth plans on the simulator's true scene instead (the\n"
    "figures before issue 12, printed as such).\n"
    "Prints pick success per object and per scene (Fig. 6) and the selection effort;\n"
    "--json writes every trial. The settled scenes are written to --scene-dir (default a\n"
    "temporary folder) for `tandem pick --scene`. Exit 0 when the protocol ran (whatever\n"
    "the success rate), 1 for a failure, 2 for bad options.";

namespace {

std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

perception::SegmentationMode ParseModeOption(const std::string& m) {
  if (m == "color") return perception::SegmentationMode::kColor;
  if (m == "range") return perception::SegmentationMode::kRange;
  if (m == "color+range") return perception::SegmentationMode::kColorRange;
  throw UsageError("--mode: '" + m + "' is not color, range or color+range");
}

}  // namespace

int RunExperimentCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scenes").Option("seed").Option("objects").Option("json").Option("scene");
  args.Option("scene-dir")
      .Option("jobs")
      .Option("grasp-cache")
      .Option("mode")
      .Flag("no-noise")
      .Flag("no-drive")
      .Flag("plan-on-truth");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  ExperimentParams p;
  p.scenes = args.GetInt("scenes", p.scenes, 1, 100);
  p.seed = static_cast<uint64_t>(args.GetInt("seed", 1, 0, 1 << 30));
  p.jobs = args.GetInt("jobs", p.jobs, 1, 16);
  if (const auto objects = args.Get("objects")) {
    p.objects = SplitNames(*objects);
    if (p.objects.empty()) throw UsageError("--objects: an empty list");
  }
  p.base_scene = args.GetOr("scene", "");
  p.scene_dir = args.GetOr("scene-dir", "");
  p.grasp_cache_dir = args.GetOr("grasp-cache", "");
  if (const auto mode = args.Get("mode")) p.mode = ParseModeOption(*mode);
  p.depth_noise = !args.Has("no-noise");
  p.drive_if_needed = !args.Has("no-drive");
  p.plan_on_truth = args.Has("plan-on-truth");
  const auto json_path = args.Get("json");

  ExperimentResult result;
  try {
    result = RunExperiment(p, [](const ExperimentTrial& t) {
      std::fprintf(stderr,
                   "[%s] %-15s strokes %d IoU %.3f fit %s%s -> %s (%d grasps tried, %d executed, "
                   "%.1f s)\n",
                   t.scene.c_str(), t.object.c_str(), t.selection.strokes, t.selection.iou,
                   t.fit_status.c_str(), t.fit_model.empty() ? "" : (" " + t.fit_model).c_str(),
                   t.status.c_str(), t.grasps_planned, t.grasps_executed, t.wall_s);
    });
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.starts_with("objects:")) throw UsageError("--" + what);
    throw;
  }
  std::printf("%s", ExperimentTables(result).c_str());
  if (json_path) {
    std::ofstream out(*json_path);
    out << ExperimentToJson(result) << "\n";
    if (!out) throw std::runtime_error("--json: cannot write " + *json_path);
    std::printf("wrote %s\n", json_path->c_str());
  }
  return kExitOk;
}

}  // namespace tandem::app

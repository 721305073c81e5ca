// `tandem fetch-back`: paper 002's fetch from the back row run headless (issue 14, item 9): the
// robot measures the table, sets its neck, segments the rows and fetches the named object by
// strategy 1, 2 or 3 (eq. 1 when auto), in physics with its simulated head camera.
#include <cstdio>
#include <string>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/wire_fetch.h"
#include "experiment/doro_fetch.h"
#include "experiment/doro_scenes.h"
#include "render/render_thread.h"
#include "scene/world.h"

namespace tandem::app {

const char* const kFetchBackUsage =
    "tandem fetch-back (--scene FILE | --height M [--config FSO|FTO|RO] [--layout-seed N])\n"
    "                  --target NAME [--behind NAME] [--strategy 1|2|3|auto (auto)]\n"
    "                  [--seed S (0)] [--no-noise] [--list-objects]\n"
    "Paper 002's fetch of an object, usually from the back row of a table of unknown height,\n"
    "run headless in physics: the head starts at its search tilt and measures the table\n"
    "(organized multi-plane segmentation), turns to eq. (2)'s neck angle, segments the objects\n"
    "into rows, finds the target by its row, color and kind, and fetches it by strategy 1 (turn\n"
    "the base, top grasp), 2 (move the front object that blocks it to the table's near edge,\n"
    "side grasp) or 3 (as 2, then segment again and take what stands behind). auto = eq. (1)\n"
    "from the measured height; a target the camera cannot see goes to strategy 3. NAME is what\n"
    "the operator says: 'back_red_bottle', 'back red bottle', 'front box'. --behind names the\n"
    "front object that hides it (strategy 3; default with a scene object name: the front object\n"
    "in its column). --height builds paper 002's scene (Fig. 10) at that table height instead\n"
    "of a file; --list-objects prints its objects' names. Prints the outcome JSON (status, "
    "table_height_m, neck_angle_rad, strategy,\n"
    "target, blocker, lifted, object (the judge's), collisions, stages). Exit 0 when the\n"
    "target was lifted, 1 when the fetch failed (the JSON says why), 2 for bad options.";

int RunFetchBackCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene").Option("height").Option("config").Option("layout-seed");
  args.Option("target").Option("behind").Option("strategy").Option("seed");
  args.Flag("no-noise").Flag("list-objects");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (args.Has("scene") == args.Has("height"))
    throw UsageError("give one of --scene FILE and --height M (paper 002's scene)");
  scene::Scene sc;
  if (args.Has("scene")) {
    sc = scene::LoadSceneFile(*args.Get("scene"));
  } else {
    experiment::DoroSceneSpec spec;
    spec.table_height_m = args.GetDouble("height", 0.8, 0.5, 1.2);
    const std::string c = args.GetOr("config", "FSO");
    if (c != "FSO" && c != "FTO" && c != "RO")
      throw UsageError("--config: '" + c + "' is not FSO, FTO or RO");
    spec.configuration = c == "FSO"   ? experiment::RowConfiguration::kFso
                         : c == "FTO" ? experiment::RowConfiguration::kFto
                                      : experiment::RowConfiguration::kRo;
    spec.seed = static_cast<uint64_t>(args.GetInt("layout-seed", 1, 0, 1 << 30));
    sc = experiment::MakeDoroScene(spec);
  }
  if (args.Has("list-objects")) {  // the scene's names (the truth): for the operator's choice
    for (const auto& o : sc.objects) std::printf("%s\n", o.name.c_str());
    return kExitOk;
  }
  const auto target = args.Get("target");
  if (!target) throw UsageError("--target NAME is required ('back_red_bottle')");
  std::string error;
  std::optional<task::FetchRequest> request;
  bool named = false;
  for (const auto& o : sc.objects) named = named || o.name == *target;
  if (named) {
    request = experiment::OperatorRequest(sc, *target, &error);
  } else if (const auto q = task::ParseObjectQuery(*target, &error)) {
    request = task::FetchRequest{};
    request->target = *q;
  }
  if (!request) throw UsageError("--target: " + error);
  if (const auto behind = args.Get("behind")) {
    const auto q = task::ParseObjectQuery(*behind, &error);
    if (!q) throw UsageError("--behind: " + error);
    request->behind = *q;
  }
  const std::string strategy = args.GetOr("strategy", "auto");
  if (strategy == "1" || strategy == "2" || strategy == "3") {
    request->strategy = std::stoi(strategy);
  } else if (strategy != "auto") {
    throw UsageError("--strategy: '" + strategy + "' is not 1, 2, 3 or auto");
  }
  request->seed = static_cast<uint64_t>(args.GetInt("seed", 0, 0, 1 << 30));
  experiment::DoroFetchParams params;
  params.noise = !args.Has("no-noise");
  render::RenderThread render(render::RendererParams{});
  const task::FetchOutcome out = experiment::RunDoroFetch(sc, *request, params, render);
  std::printf("%s\n", FetchOutcomeJson(out).dump(2).c_str());
  return out.success() ? kExitOk : kExitFailure;
}

}  // namespace tandem::app

// `tandem pick`: a pick and place of one scene object, run headless in physics, planned on
// the simulator's truth (the oracle, experiment/oracle_world.h): a check of the planner and
// physics, not of perception.
#include <cstdio>
#include <string>

#include "app/cli_args.h"
#include "app/robot_commands.h"
#include "app/task_names.h"
#include "app/wire_outcomes.h"
#include "experiment/oracle_world.h"
#include "scene/kinematics.h"
#include "scene/robot_model.h"
#include "scene/scene_robot.h"
#include "scene/world.h"

namespace tandem::app {

const char* const kPickUsage =
    "tandem pick [--scene FILE] --object NAME [--grasp N] [--place x,y] [--grasp-cache DIR]\n"
    "            [--no-drive] [--seed S (0)]\n"
    "tandem pick [--scene FILE] --list-objects\n"
    "Picks the object with its grasps tried best first (or grasp N of that list) and places\n"
    "it at world (x, y) m on the table (default: where it stood), in Bullet physics with the\n"
    "arm planned stage by stage (OMPL, Bullet collision checks). Prints the outcome JSON:\n"
    "status, lifted, placed, collisions {minor, major}, per-stage status and timings.\n"
    "When the arm reaches none of the grasps from where the base stands, the base first\n"
    "drives to a pose near the table that does (collision checked; \"drove\", \"base\" and\n"
    "\"drive\" in the JSON); --no-drive refuses and the pick fails as unreachable.\n"
    "--seed seeds the planning (IK restarts, planner, shortcuts): the same seed plans the same\n"
    "way. --scene defaults to the scene `tandem serve` starts with. Exit 0 success, 1 the pick\n"
    "failed (JSON says why), 2 bad options, unknown object or grasp out of range.";

namespace {

Eigen::Vector2d ParsePlace(const std::string& text) {
  double x = 0, y = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &x, &y, &tail) != 2) {
    throw UsageError("--place: '" + text + "' is not x,y in meters (world frame)");
  }
  return {x, y};
}

}  // namespace

int RunPick(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene").Option("object").Option("grasp").Option("place").Option("grasp-cache");
  args.Option("seed");
  args.Flag("list-objects").Flag("no-drive");
  args.Parse(argv);
  if (!args.positional().empty()) {
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  }
  const std::string scene_path = args.GetOr("scene", scene::DefaultScenePath().string());
  const scene::Scene scene = scene::LoadSceneFile(scene_path);
  if (args.Has("list-objects")) {
    for (const auto& o : scene.objects) std::printf("%s\n", o.name.c_str());
    return 0;
  }
  const auto object = args.Get("object");
  if (!object) throw UsageError("--object NAME is required (--list-objects lists them)");
  bool known = false;
  std::string names;
  for (const auto& o : scene.objects) {
    known = known || o.name == *object;
    names += (names.empty() ? "" : ", ") + o.name;
  }
  if (!known) {
    throw UsageError("--object: no object '" + *object + "' in " + scene_path +
                     " (objects: " + names + ")");
  }

  const auto robot = scene::LoadPlacedRobot(scene.robot);
  const std::vector<double> q_home = scene::InitialJointPositions(robot, scene.robot);
  PickRunnerParams params = task::PickRunnerParamsFor(robot);
  params.grasp_cache_dir = args.GetOr("grasp-cache", "");
  PickRunner runner(scene, robot, q_home, params);
  PickRequest request = experiment::OraclePick(runner, *object).value();
  request.drive_if_needed = !args.Has("no-drive");
  request.seed = static_cast<uint64_t>(args.GetInt("seed", 0, 0, 1 << 30));
  if (args.Has("grasp")) {
    const int n =
        static_cast<int>(experiment::OracleGrasps(runner, *request.perceived_object).size());
    if (n == 0) throw UsageError("--grasp: '" + *object + "' has no grasps");
    request.grasp_index = args.GetInt("grasp", 0, 0, n - 1);
  }
  if (const auto place = args.Get("place")) request.place_xy_W = ParsePlace(*place);
  const PickOutcome outcome = runner.Run(request);
  auto json = PickOutcomeJson(outcome);
  json["planning_world"] = "oracle";
  std::printf("%s\n", json.dump(2).c_str());
  return outcome.success() ? 0 : 1;
}

}  // namespace tandem::app

// `tandem plan`: a joint-space plan between two joint vectors of any URDF.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/cli_args.h"
#include "app/robot_commands.h"
#include "planning/joint_space_planner.h"
#include "planning/kinematic_chain.h"
#include "planning/trajectory.h"
#include "scene/kinematics.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "sim/collision_checker.h"

namespace tandem::app {

const char* const kPlanUsage =
    "tandem plan URDF --from q1,q2,... --to q1,q2,... [--joints NAME,...]\n"
    "            [--base LINK --tip LINK] [--planner rrtconnect|rrt|prm|bitstar|kpiece1|\n"
    "            lazyprm|rrtstar] [--timeout S] [--padding M] [--scene FILE] [--seed N]\n"
    "            [--package-path DIR]... [--package NAME=DIR]...\n"
    "Plans a collision-free joint-space path (OMPL, Bullet collision checks at 0.5% motion\n"
    "resolution) and prints it as JSON with its time parameterisation. The joints: --joints,\n"
    "or the chain --base -> --tip, or every movable joint. Collisions: the robot with itself\n"
    "only, unless --scene places it (at the scene's base pose) among the table and objects.\n"
    "Exit 0 solved, 1 not solved (JSON says why), 2 bad options.";

namespace {

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

std::vector<double> ParseVector(const std::string& field, const std::string& text, size_t n) {
  std::vector<double> out;
  for (const auto& item : SplitCommas(text)) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') {
      std::string message = "--" + field;
      message += ": '" + item + "' is not a number";
      throw UsageError(message);
    }
    out.push_back(v);
  }
  if (out.size() != n) {
    throw UsageError("--" + field + " has " + std::to_string(out.size()) + " values, the " +
                     std::to_string(n) + " planned joints need " + std::to_string(n));
  }
  return out;
}

std::string PlannerName(const std::string& given) {
  static const char* const kNames[] = {"RRTConnect", "RRT",     "PRM",    "BITstar",
                                       "KPIECE1",    "LazyPRM", "RRTstar"};
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  for (const char* name : kNames) {
    if (lower(name) == lower(given)) return name;
  }
  throw UsageError("--planner: unknown planner '" + given +
                   "' (rrtconnect, rrt, prm, bitstar, kpiece1, lazyprm, rrtstar)");
}

/** The planned joints: --joints, else the chain's variables, else every movable joint. */
std::vector<std::string> PlannedJoints(const CliArgs& args, const scene::RobotModel& model) {
  if (const auto joints = args.Get("joints")) return SplitCommas(*joints);
  std::vector<std::string> out;
  if (args.Has("base") || args.Has("tip")) {
    if (!args.Has("base") || !args.Has("tip")) throw UsageError("--base and --tip go together");
    const planning::KinematicChain chain(model, *args.Get("base"), *args.Get("tip"));
    for (const int j : chain.variable_joints()) out.push_back(model.joints()[j].name);
    return out;
  }
  for (const auto& j : model.joints()) {
    if (j.q_index >= 0) out.push_back(j.name);
  }
  return out;
}

}  // namespace

int RunPlan(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("from").Option("to").Option("joints").Option("base").Option("tip");
  args.Option("planner").Option("timeout").Option("padding").Option("scene").Option("seed");
  args.Option("package-path", true).Option("package", true);
  args.Parse(argv);
  if (args.positional().size() != 1) throw UsageError("expected exactly one URDF file");
  if (!args.Has("from") || !args.Has("to")) throw UsageError("--from and --to are required");
  scene::Scene scene;
  sim::CollisionCheckerParams checker_params;
  if (const auto path = args.Get("scene")) {
    scene = scene::LoadSceneFile(*path);
  } else {
    checker_params.include_floor = false;
    checker_params.include_table = false;
  }
  scene::RobotLoadOptions options;
  for (const auto& dir : scene.robot.package_paths) options.resolver.AddSearchPath(dir);
  for (const auto& [name, dir] : scene.robot.packages) options.resolver.MapPackage(name, dir);
  for (const auto& dir : args.GetAll("package-path")) options.resolver.AddSearchPath(dir);
  for (const auto& spec : args.GetAll("package")) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--package expects NAME=DIR, got '" + spec + "'");
    }
    options.resolver.MapPackage(spec.substr(0, eq), spec.substr(eq + 1));
  }
  const auto model = scene::RobotModel::LoadUrdfFile(args.positional()[0], options);

  planning::JointSpace space;
  try {
    space = planning::MakeJointSpace(model, PlannedJoints(args, model));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--joints/--base/--tip: ") + e.what());
  }
  const auto from = ParseVector("from", *args.Get("from"), space.size());
  const auto to = ParseVector("to", *args.Get("to"), space.size());
  planning::PlanParams params;
  params.planner = PlannerName(args.GetOr("planner", "rrtconnect"));
  params.timeout_s = args.GetDouble("timeout", 2.0, 1e-3, 600.0);
  params.seed = static_cast<uint64_t>(args.GetInt("seed", 0, 0, 1 << 30));
  const double padding = args.GetDouble("padding", args.Has("scene") ? 0.01 : 0.0, 0.0, 0.5);

  // The other joints stay at their defaults (zero within limits); the scene's joints, if any.
  std::vector<double> q = model.DefaultPositions();
  for (const auto& [joint, value] : scene.robot.joint_positions) {
    if (model.FindJoint(joint)) scene::SetJointPosition(model, joint, value, q);
  }
  sim::CollisionChecker checker(scene, model, {q}, checker_params);
  const planning::ValidityFn valid = [&](const std::vector<double>& qs) {
    std::vector<double> full = q;
    space.Insert(qs, full);
    return !checker.InCollision(full, padding);
  };
  const planning::PlanResult r = planning::PlanJointPath(space, from, to, valid, params);

  nlohmann::json j;
  j["status"] = planning::PlanStatusName(r.status);
  j["reason"] = r.reason;
  j["planner"] = params.planner;
  j["joints"] = space.names;
  j["path"] = r.path;
  j["planning_time_ms"] = 1e3 * r.planning_time_s;
  j["simplify_time_ms"] = 1e3 * r.simplify_time_s;
  j["raw_waypoints"] = r.raw_waypoints;
  j["validity_checks"] = r.validity_checks;
  j["padding_m"] = padding;
  j["self_collision_only"] = !args.Has("scene");
  if (r.status == planning::PlanStatus::kSolved) {
    const auto traj = planning::Trajectory::FromPath(space, r.path);
    j["duration_s"] = traj.duration_s();
    j["waypoint_times_s"] = traj.waypoint_times_s();
  }
  std::printf("%s\n", j.dump(2).c_str());
  return r.status == planning::PlanStatus::kSolved ? 0 : 1;
}

}  // namespace tandem::app

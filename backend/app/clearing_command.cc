// `tandem clear`: paper 001's clearing task (section 7, Fig. 9) run headless in simulation.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/clearing_task.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/facet_routes.h"
#include "app/job_routes.h"
#include "app/selection_fitter.h"
#include "app/task_names.h"
#include "app/wire_outcomes.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "store/store.h"

namespace tandem::app {

const char* const kClearUsage =
    "tandem clear [--scene FILE (scenes/rubble.json)] [--max-actions N (20)] [--seed S (1)]\n"
    "             [--sim-speed X (0 = as fast as physics runs)] [--no-noise] [--out DIR]\n"
    "             [--data-dir DIR]\n"
    "Paper 001's clearing task in simulation: snapshot -> facets -> the largest facet that\n"
    "offers a grasp (else a push) -> the compliant action, dropping grasped objects into the\n"
    "scene's bin, until no facet remains on the table (or N actions, or 4 failures in a row).\n"
    "Prints each action's facet, object, outcome and time; --out writes clearing.json and\n"
    "each step's snapshot color and facets images. Jobs are recorded in DIR/tandem.sqlite.\n"
    "Exit 0 when the table was cleared, 1 when the run stopped with objects left, 2 for bad\n"
    "options.";

namespace {

// The store's record of a finished job (its compliant outcome, when it has one).
JobRecord RecordOfJob(const JobInfo& j) {
  JobRecord r;
  r.job_id = j.id;
  r.created_unix_ms = j.created_unix_ms;
  r.finished_unix_ms = j.finished_unix_ms;
  r.origin = j.request.origin;
  r.state = JobStateName(j.state);
  if (j.compliant_outcome) {
    r.object = j.compliant_outcome->object;
    r.status = StatusName(j.compliant_outcome->status);
    r.lifted = j.compliant_outcome->lifted;
    r.placed = j.compliant_outcome->in_bin;
  }
  r.job_json = JobJson(j).dump();
  return r;
}

// Prints one action's line; with `out_dir`, writes its snapshot's color and facets images.
void ReportAction(const ClearingAction& a, const FacetService& facets, const Workstation& ws,
                  const std::optional<std::string>& out_dir) {
  std::printf("%2d  %-10s facet %2d of %2d  %-5s %-14s %-13s %6.1f s  (%s)\n", a.n,
              a.facets_id.c_str(), a.facet, a.facets_on_table, a.action.c_str(),
              a.object.empty() ? "-" : a.object.c_str(), a.status.c_str(), a.time_s,
              a.reason.c_str());
  std::fflush(stdout);
  if (out_dir) {
    const auto rec = facets.Find(a.facets_id);
    const auto snap = rec ? ws.FindSnapshot(rec->snapshot_id) : nullptr;
    const std::filesystem::path base =
        std::filesystem::path(*out_dir) / ("step" + std::to_string(a.n));
    if (snap) WriteFileBytes(base.string() + "_color.png", EncodePng(snap->color));
    if (rec) WriteFileBytes(base.string() + "_facets.png", EncodePng(rec->colored));
  }
}

// Prints the run's end: state, message, actions, successes, mean time and facets left.
void PrintSummary(const ClearingState& s) {
  int ok = 0;
  double total = 0;
  for (const auto& a : s.actions) {
    ok += a.status == "success" ? 1 : 0;
    total += a.time_s;
  }
  std::printf("%s: %s; %d actions, %d succeeded, %.1f s per action, %d facets left\n",
              s.state.c_str(), s.message.c_str(), static_cast<int>(s.actions.size()), ok,
              s.actions.empty() ? 0.0 : total / s.actions.size(), s.remaining_facets);
}

}  // namespace

int RunClearCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene").Option("max-actions").Option("seed").Option("sim-speed").Option("out");
  args.Option("data-dir").Flag("no-noise");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  ClearingParams cp;
  cp.max_actions = args.GetInt("max-actions", cp.max_actions, 1, 200);
  cp.noise = !args.Has("no-noise");
  const std::string scene =
      args.GetOr("scene", (scene::ResourceRoot() / "scenes" / "rubble.json").string());
  if (!std::filesystem::exists(scene)) throw UsageError("--scene: no file " + scene);
  const auto out_dir = args.Get("out");
  if (out_dir) std::filesystem::create_directories(*out_dir);
  const std::filesystem::path data_dir =
      args.GetOr("data-dir", (std::filesystem::temp_directory_path() / "tandem_clear").string());
  auto db = store::Store::Open(data_dir);

  WorkstationParams wp;
  wp.scene_path = scene;
  wp.store = db.get();
  wp.seed = static_cast<uint64_t>(args.GetInt("seed", 1, 0, 1 << 30));
  Workstation ws(wp);
  RobotExecutorParams ep;
  ep.sim_speed = args.GetDouble("sim-speed", 0.0, 0.0, 100.0);
  ep.runner.grasp_cache_dir = GraspCacheDir(ws).string();
  auto recorder = std::make_shared<JobRecorder>(db->data_dir());
  RobotExecutor ex(
      ws.scene(), ws.robot(), ws.joint_positions(), ep,
      [recorder](const JobInfo& j) {
        if (IsTerminal(j.state)) recorder->Record(RecordOfJob(j));
      },
      [&ws](const WorldState& w) { ws.SetWorldState(w.q, w.X_WO); });
  auto facets = MakeFacetService(ws);
  size_t printed = 0;
  ClearingTask task(ws, ex, *facets, [&](const ClearingState& s) {
    for (; printed < s.actions.size(); ++printed)
      ReportAction(s.actions[printed], *facets, ws, out_dir);
  });
  ex.WaitIdle(60);  // the executor settles the pile before the first snapshot
  task.Start(cp);
  task.Wait(24 * 3600.0);
  const ClearingState s = task.State();
  task.Shutdown();
  PrintSummary(s);
  if (out_dir) {
    std::ofstream f(std::filesystem::path(*out_dir) / "clearing.json");
    f << ClearingStateJson(s).dump() << "\n";
  }
  return s.state == "done" ? kExitOk : kExitFailure;
}

}  // namespace tandem::app

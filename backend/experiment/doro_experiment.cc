// Paper 002's experiment in simulation (Figs. 11-13): the trials, run on worker threads, and
// their tables beside the paper's figures.
#include "experiment/doro_experiment.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/stopwatch.h"
#include "render/render_thread.h"
#include "scene/scene_robot.h"

namespace tandem::experiment {
namespace {

double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/** The trials to run, in order: known heights first, then the unknown-height scenario. */
std::vector<DoroTrial> Plan(const DoroExperimentParams& p) {
  std::vector<DoroTrial> out;
  std::mt19937_64 rng(p.seed);
  for (const int s : p.strategies) {
    for (const double h : p.heights) {
      for (const auto c : p.configurations) {
        for (int k = 0; k < p.trials; ++k) {
          DoroTrial t;
          t.strategy = s;
          t.table_height_m = h;
          t.configuration = c;
          t.trial = k;
          t.layout_seed = rng();
          out.push_back(t);
        }
      }
    }
  }
  for (const auto c : p.configurations) {
    for (int k = 0; k < p.unknown_trials; ++k) {
      DoroTrial t;
      t.strategy = 0;
      t.table_height_m = 0.70 + 0.30 * Uniform01(rng);
      t.configuration = c;
      t.trial = k;
      t.layout_seed = rng();
      out.push_back(t);
    }
  }
  return out;
}

void RunTrial(const DoroExperimentParams& p, const scene::RobotModel& robot,
              render::RenderThread& render, const CancelToken& cancel, DoroTrial& t) {
  const scene::Scene sc = MakeDoroScene({t.table_height_m, t.configuration, t.layout_seed});
  // The simulated operator names one of the back row's objects at random (the layout's seed).
  std::vector<std::string> back;
  for (const auto& o : sc.objects) {
    if (o.name.rfind("back_", 0) == 0) back.push_back(o.name);
  }
  t.target = back[static_cast<size_t>(t.layout_seed % back.size())];
  task::FetchRequest request = OperatorRequest(sc, t.target, nullptr).value();
  if (t.strategy > 0) request.strategy = t.strategy;
  request.seed = t.layout_seed;
  DoroFetchParams fp = p.fetch;
  fp.noise_seed = static_cast<uint32_t>(t.layout_seed);
  t.outcome = RunDoroFetch(sc, robot, request, fp, render, cancel);
  t.target_visible = false;
  for (const auto& o : t.outcome.scene.objects) {
    t.target_visible = t.target_visible || request.target.Matches(o);
  }
  t.success = t.outcome.lifted && t.outcome.object == t.target;
}

DoroCell& CellFor(std::vector<DoroCell>& cells, int strategy, double h, RowConfiguration c) {
  for (auto& cell : cells) {
    if (cell.strategy == strategy && cell.table_height_m == h && cell.configuration == c) {
      return cell;
    }
  }
  DoroCell cell;
  cell.strategy = strategy;
  cell.table_height_m = h;
  cell.configuration = c;
  cells.push_back(cell);
  return cells.back();
}

}  // namespace

void DoroExperimentParams::Validate() const {
  const auto require = [](bool ok, const char* field, const char* what) {
    if (!ok)
      throw std::invalid_argument(std::string("DoroExperimentParams.") + field + ": " + what);
  };
  require(trials >= 0 && trials <= 100, "trials", "must be in [0, 100]");
  require(unknown_trials >= 0 && unknown_trials <= 100, "unknown_trials", "must be in [0, 100]");
  require(threads >= 1 && threads <= 8, "threads", "must be in [1, 8]");
  for (const double h : heights) require(h >= 0.5 && h <= 1.2, "heights", "each in [0.5, 1.2] m");
  for (const int s : strategies) require(s >= 1 && s <= 3, "strategies", "each 1, 2 or 3");
  fetch.fetch.Validate();
}

DoroExperimentResult RunDoroExperiment(const DoroExperimentParams& p, const CancelToken& cancel,
                                       const std::function<void(int, int)>& progress) {
  p.Validate();
  const Stopwatch clock;
  DoroExperimentResult r;
  r.params = p;
  r.trials = Plan(p);
  const int total = static_cast<int>(r.trials.size());
  std::atomic<int> next{0};
  int done = 0;
  std::mutex mu;
  const auto worker = [&] {
    render::RenderThread render(render::RendererParams{});
    // Every scene carries the same Doro (scenes/doro_rows.json's): load it once per worker.
    const scene::RobotModel robot = scene::LoadPlacedRobot(MakeDoroScene({}).robot);
    for (int i = next++; i < total && !cancel.cancelled(); i = next++) {
      RunTrial(p, robot, render, cancel, r.trials[static_cast<size_t>(i)]);
      // Each trial's scene makes its own object meshes; the renderer caches meshes by pointer
      // until told to let go of those nothing else holds.
      render.Submit([](render::Renderer& rr) { rr.TrimMeshCache(); }).get();
      const std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) progress(done, total);
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::min(p.threads, std::max(1, total)); ++k) threads.emplace_back(worker);
  for (auto& th : threads) th.join();
  r.cancelled = cancel.cancelled();
  for (const auto& t : r.trials) {
    if (t.outcome.stages.empty() && r.cancelled) continue;  // not run
    DoroCell& cell = t.strategy > 0
                         ? CellFor(r.known, t.strategy, t.table_height_m, t.configuration)
                         : CellFor(r.unknown, 0, -1, t.configuration);
    ++cell.trials;
    cell.successes += t.success;
    cell.collisions += t.outcome.collisions();
    r.sim_time_s += t.outcome.sim_time_s;
  }
  r.wall_s = clock.seconds();
  return r;
}

std::string PaperSuccess(int strategy, double h, RowConfiguration c) {
  const bool h70 = h < 0.75;
  switch (strategy) {
    case 1:
      return h70 ? "60-80%" : "0%";
    case 2:
      if (h70) return "~30%";
      if (c == RowConfiguration::kFto && h > 0.85) return "0%";
      return c == RowConfiguration::kFto ? "low" : "60-80%";
    case 3:
      return h70 ? "20-30%" : "70-80%";
    default:
      return ">75%";
  }
}

std::string PaperCollisions(int strategy, double h) {
  if (strategy == 0) return "~5";
  if (strategy == 1) return h < 0.75 ? "~7" : "-";
  if (strategy == 3 && h >= 0.75) return h < 0.85 ? "~6" : h < 0.95 ? "~8" : "~10";
  return "-";
}

std::string DoroExperimentTables(const DoroExperimentResult& r) {
  std::ostringstream os;
  char line[256];
  os << "Fig. 11 (success, back-row target lifted) and Fig. 12 (collisions: robot contacts with\n"
        "the table and other objects, plus objects knocked over; total over the cell's trials)\n";
  std::snprintf(line, sizeof line, "%-8s %-6s %-6s %7s %9s %10s %10s %11s\n", "strategy", "height",
                "config", "trials", "success", "paper", "collisions", "paper (avg)");
  os << line;
  for (const auto& c : r.known) {
    std::snprintf(line, sizeof line, "%-8d %-6.2f %-6s %7d %8.0f%% %10s %10d %11s\n", c.strategy,
                  c.table_height_m, ConfigurationName(c.configuration), c.trials,
                  100 * c.success_rate(),
                  PaperSuccess(c.strategy, c.table_height_m, c.configuration).c_str(), c.collisions,
                  PaperCollisions(c.strategy, c.table_height_m).c_str());
    os << line;
  }
  os << "\nFig. 13 (unknown table heights in [0.70, 1.00) m, strategy by eq. (1))\n";
  std::snprintf(line, sizeof line, "%-6s %7s %9s %10s %10s %11s\n", "config", "trials", "success",
                "paper", "collisions", "paper (avg)");
  os << line;
  int n = 0, ok = 0;
  for (const auto& c : r.unknown) {
    std::snprintf(line, sizeof line, "%-6s %7d %8.0f%% %10s %10d %11s\n",
                  ConfigurationName(c.configuration), c.trials, 100 * c.success_rate(), ">75%",
                  c.collisions, "~5");
    os << line;
    n += c.trials;
    ok += c.successes;
  }
  if (n > 0) {
    std::snprintf(line, sizeof line, "%-6s %7d %8.0f%% %10s\n", "all", n, 100.0 * ok / n, ">75%");
    os << line;
  }
  std::snprintf(line, sizeof line, "\n%zu trials, wall %.1f s, simulated %.1f s%s\n",
                r.trials.size(), r.wall_s, r.sim_time_s, r.cancelled ? " (cancelled)" : "");
  os << line;
  return os.str();
}

}  // namespace tandem::experiment

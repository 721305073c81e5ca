// `tandem doro-experiment`: paper 002's experiment in simulation (Figs. 11-13), its tables
// beside the paper's, report.json and SVG plots.
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/wire_fetch.h"
#include "common/image_io.h"
#include "experiment/doro_experiment.h"
#include "experiment/svg_plot.h"

namespace tandem::app {

namespace fs = std::filesystem;
namespace ex = tandem::experiment;

const char* const kDoroExperimentUsage =
    "tandem doro-experiment [--trials N (10)] [--unknown-trials N (10)] [--seed S (1)]\n"
    "                       [--threads N (2)] [--heights 0.7,0.8,0.9,1.0] [--strategies 1,2,3]\n"
    "                       [--configs FSO,FTO,RO] [--side-height-fraction F (0.55)]\n"
    "                       [--out DIR]\n"
    "Paper 002's experiment in physics: each strategy at each table height and FSO / FTO / RO\n"
    "configuration, N trials with a new layout and a random back-row target each, then N\n"
    "trials per configuration at random heights in [0.70, 1.00) m with eq. (1) choosing the\n"
    "strategy. The robot decides only from its simulated head camera; the judge (physics)\n"
    "scores: success = the named target lifted. Prints Fig. 11 (success), Fig. 12\n"
    "(collisions) and Fig. 13 (unknown heights) beside the paper's values; --out writes\n"
    "report.json (every trial's outcome), fig11.svg, fig12.svg, fig13.svg and tables.txt.\n"
    "--side-height-fraction: where the side grasps hold an object, as a fraction of its seen\n"
    "height (an ablation). Exit 0 when it ran, 2 for bad options.";

namespace {

template <typename T, typename F>
std::vector<T> ParseList(const std::string& option, const std::string& text, F parse) {
  std::vector<T> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    try {
      out.push_back(parse(item));
    } catch (const std::exception&) {
      std::string why = "--" + option;
      why += ": '" + item;
      why += "' is not valid in '" + text;
      throw UsageError(why + "'");
    }
  }
  if (out.empty()) throw UsageError("--" + option + ": empty list");
  return out;
}

ex::RowConfiguration ParseConfig(const std::string& s) {
  if (s == "FSO") return ex::RowConfiguration::kFso;
  if (s == "FTO") return ex::RowConfiguration::kFto;
  if (s == "RO") return ex::RowConfiguration::kRo;
  throw std::invalid_argument(s);
}

/** A paper figure's text ("60-80%", "~7", ">75%") as a bar value; -1 when it gives none. */
double PaperValue(const std::string& s) {
  double a = 0, b = 0;
  if (std::sscanf(s.c_str(), "%lf-%lf", &a, &b) == 2) return 0.5 * (a + b);
  if (std::sscanf(s.c_str(), "~%lf", &a) == 1 || std::sscanf(s.c_str(), ">%lf", &a) == 1 ||
      std::sscanf(s.c_str(), "%lf", &a) == 1)
    return a;
  return -1;
}

void WritePlots(const ex::DoroExperimentResult& r, const fs::path& out) {
  ex::BarChart success{"Fig. 11: back-row target lifted, known heights",
                       "success %",
                       {"ours", "paper (text)"},
                       {},
                       100};
  ex::BarChart collisions{"Fig. 12: collisions per cell (total over its trials)",
                          "collisions",
                          {"ours", "paper (text, avg)"},
                          {},
                          0};
  for (const auto& c : r.known) {
    char label[64];
    std::snprintf(label, sizeof label, "S%d %.0fcm %s", c.strategy, 100 * c.table_height_m,
                  ex::ConfigurationName(c.configuration));
    success.groups.push_back(
        {label,
         {100 * c.success_rate(),
          PaperValue(ex::PaperSuccess(c.strategy, c.table_height_m, c.configuration))}});
    collisions.groups.push_back({label,
                                 {static_cast<double>(c.collisions),
                                  PaperValue(ex::PaperCollisions(c.strategy, c.table_height_m))}});
  }
  ex::BarChart unknown{"Fig. 13: unknown table heights, strategy by eq. (1)",
                       "success % / collisions",
                       {"success % (ours)", "paper success", "collisions (ours)", "paper coll."},
                       {},
                       100};
  for (const auto& c : r.unknown) {
    unknown.groups.push_back({ex::ConfigurationName(c.configuration),
                              {100 * c.success_rate(), 75, static_cast<double>(c.collisions), 5}});
  }
  WriteFileText(out / "fig11.svg", ex::BarChartSvg(success));
  WriteFileText(out / "fig12.svg", ex::BarChartSvg(collisions));
  WriteFileText(out / "fig13.svg", ex::BarChartSvg(unknown));
}

nlohmann::json ReportJson(const ex::DoroExperimentResult& r) {
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : r.trials) {
    nlohmann::json o = FetchOutcomeJson(t.outcome);
    o.erase("scene");
    o.erase("rescene");
    trials.push_back({{"strategy", t.strategy},
                      {"table_height_m", t.table_height_m},
                      {"configuration", ex::ConfigurationName(t.configuration)},
                      {"trial", t.trial},
                      {"layout_seed", t.layout_seed},
                      {"target", t.target},
                      {"target_visible", t.target_visible},
                      {"success", t.success},
                      {"outcome", o}});
  }
  const auto cells = [](const std::vector<ex::DoroCell>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& c : v) {
      a.push_back(
          {{"strategy", c.strategy},
           {"table_height_m", c.table_height_m},
           {"configuration", ex::ConfigurationName(c.configuration)},
           {"trials", c.trials},
           {"successes", c.successes},
           {"success_rate", c.success_rate()},
           {"collisions", c.collisions},
           {"paper_success", ex::PaperSuccess(c.strategy, c.table_height_m, c.configuration)},
           {"paper_collisions", ex::PaperCollisions(c.strategy, c.table_height_m)}});
    }
    return a;
  };
  return {{"experiment", "paper 002, Figs. 11-13"},
          {"protocol",
           "Doro in Bullet physics, Kinect-noise head camera; per trial a new Fig. 10 layout and a "
           "random back-row target named by row, color and kind; success = that object lifted"},
          {"seed", r.params.seed},
          {"trials_per_cell", r.params.trials},
          {"unknown_trials_per_configuration", r.params.unknown_trials},
          {"known", cells(r.known)},
          {"unknown", cells(r.unknown)},
          {"wall_s", r.wall_s},
          {"sim_time_s", r.sim_time_s},
          {"cancelled", r.cancelled},
          {"trials", trials}};
}

}  // namespace

int RunDoroExperimentCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("trials").Option("unknown-trials").Option("seed").Option("threads");
  args.Option("heights").Option("strategies").Option("configs").Option("out");
  args.Option("side-height-fraction");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  ex::DoroExperimentParams p;
  p.trials = args.GetInt("trials", 10, 0, 100);
  p.unknown_trials = args.GetInt("unknown-trials", 10, 0, 100);
  p.seed = static_cast<uint64_t>(args.GetInt("seed", 1, 0, 1 << 30));
  p.threads = args.GetInt("threads", 2, 1, 8);
  p.fetch.fetch.side_height_fraction =
      args.GetDouble("side-height-fraction", p.fetch.fetch.side_height_fraction, 0.05, 0.95);
  if (const auto h = args.Get("heights")) {
    p.heights = ParseList<double>("heights", *h, [](const std::string& s) {
      const double v = std::stod(s);
      if (!(v >= 0.5 && v <= 1.2)) throw std::invalid_argument(s);
      return v;
    });
  }
  if (const auto s = args.Get("strategies")) {
    p.strategies = ParseList<int>("strategies", *s, [](const std::string& x) {
      if (x != "1" && x != "2" && x != "3") throw std::invalid_argument(x);
      return std::stoi(x);
    });
  }
  if (const auto c = args.Get("configs")) {
    p.configurations = ParseList<ex::RowConfiguration>("configs", *c, ParseConfig);
  }
  const ex::DoroExperimentResult r = ex::RunDoroExperiment(p, {}, [](int done, int total) {
    std::fprintf(stderr, "\rtrial %d of %d", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  });
  const std::string tables = ex::DoroExperimentTables(r);
  std::printf("%s", tables.c_str());
  if (const auto out = args.Get("out")) {
    fs::create_directories(*out);
    WriteFileText(fs::path(*out) / "report.json", ReportJson(r).dump(2) + "\n");
    WriteFileText(fs::path(*out) / "tables.txt", tables);
    WritePlots(r, *out);
    std::printf("wrote %s/report.json, tables.txt, fig11.svg, fig12.svg, fig13.svg\n",
                out->c_str());
  }
  return kExitOk;
}

}  // namespace tandem::app

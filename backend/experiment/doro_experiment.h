#pragma once
/**
 * @file Paper 002's experiment (section 6, Figs. 11-13) in simulation: every strategy at every
 * known table height (70, 80, 90, 100 cm) in the FSO, FTO and RO configurations, `trials` times
 * each with a new layout and a randomly chosen back-row target; then the unknown-height scenario
 * (random heights in 70-100 cm, eq. (1) choosing the strategy). A trial succeeds when the
 * target itself was lifted (the judge's truth: the robot lifted the object the operator named);
 * its collisions are the robot's contacts with the table and non-target objects plus the
 * objects knocked over (FetchOutcome::collisions).
 */

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/cancel.h"
#include "experiment/doro_fetch.h"
#include "experiment/doro_scenes.h"

namespace tandem::experiment {

struct DoroExperimentParams {
  int trials = 10;  ///< per strategy, height and configuration (1..100)
  std::vector<double> heights = {0.70, 0.80, 0.90, 1.00};
  std::vector<RowConfiguration> configurations = {RowConfiguration::kFso, RowConfiguration::kFto,
                                                  RowConfiguration::kRo};
  std::vector<int> strategies = {1, 2, 3};
  /** Unknown-height trials per configuration (0..100); heights uniform in [0.70, 1.00) m. */
  int unknown_trials = 10;
  uint64_t seed = 1;
  DoroFetchParams fetch;
  /** Trials run on this many threads at once, each with its own renderer and physics (1..8). */
  int threads = 2;
  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

struct DoroTrial {
  int strategy = 0;  ///< asked for; 0 = automatic (eq. 1)
  double table_height_m = 0;
  RowConfiguration configuration = RowConfiguration::kFso;
  int trial = 0;
  uint64_t layout_seed = 0;
  std::string target;          ///< the truth name the simulated operator asked for
  bool target_visible = true;  ///< the robot's segmentation had an object matching it
  task::FetchOutcome outcome;
  bool success = false;  ///< the target itself lifted
};

/** One bar of Figs. 11-13. */
struct DoroCell {
  int strategy = 0;           ///< 0 = automatic
  double table_height_m = 0;  ///< -1 for the unknown-height scenario
  RowConfiguration configuration = RowConfiguration::kFso;
  int trials = 0, successes = 0, collisions = 0;
  double success_rate() const { return trials > 0 ? static_cast<double>(successes) / trials : 0; }
};

struct DoroExperimentResult {
  DoroExperimentParams params;
  std::vector<DoroTrial> trials;
  std::vector<DoroCell> known;    ///< strategy x height x configuration
  std::vector<DoroCell> unknown;  ///< automatic, per configuration
  double wall_s = 0, sim_time_s = 0;
  bool cancelled = false;
};

/** Runs the experiment; `progress(done, total)` after every trial (from the worker threads, one
 * at a time). Stops early (cancelled) when `cancel` is. */
DoroExperimentResult RunDoroExperiment(
    const DoroExperimentParams& params, const CancelToken& cancel = {},
    const std::function<void(int done, int total)>& progress = {});

/** Figs. 11, 12 and 13 as text tables, ours beside the paper's. */
std::string DoroExperimentTables(const DoroExperimentResult& result);

/** The paper's figure for a cell, as its text states it ("60-80 %", "~7"): for the tables. */
std::string PaperSuccess(int strategy, double table_height_m, RowConfiguration c);
std::string PaperCollisions(int strategy, double table_height_m);

}  // namespace tandem::experiment

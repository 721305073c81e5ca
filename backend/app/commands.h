#pragma once
/** @file The `tandem` subcommands. Each returns the process exit code. */

#include <string>
#include <vector>

namespace tandem::app {

/** Exit codes scripts can rely on. */
enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitUsage = 2 };

/** A subcommand: its name, one line of help, its usage text, and its body. */
struct Command {
  const char* name;
  const char* summary;
  const char* usage;
  int (*run)(const std::vector<std::string>& args);
};

int RunServe(const std::vector<std::string>& args);
int RunSnapshot(const std::vector<std::string>& args);
int RunRobot(const std::vector<std::string>& args);
int RunSegment(const std::vector<std::string>& args);
int RunSelect(const std::vector<std::string>& args);

/** `tandem experiment` (experiment/pick_experiment.h): paper 000's protocol in simulation. */
int RunExperimentCommand(const std::vector<std::string>& args);
/** Usage of `tandem experiment`. */
extern const char* const kExperimentUsage;

/**
 * `tandem grasp-trials` (experiment/grasp_trials.h): paper 001's grasp repeatability
 * experiment. Prints a table and the JSON. Throws UsageError for bad options.
 */
int RunGraspTrialsCommand(const std::vector<std::string>& args);
extern const char* const kGraspTrialsUsage;

/** `tandem fetch-back` (fetch_command.cc): paper 002's fetch from the back row, headless. */
int RunFetchBackCommand(const std::vector<std::string>& args);
extern const char* const kFetchBackUsage;

/** `tandem doro-experiment` (doro_experiment_command.cc): paper 002's Figs. 11-13. */
int RunDoroExperimentCommand(const std::vector<std::string>& args);
extern const char* const kDoroExperimentUsage;

/** `tandem clear` (clearing_command.cc): paper 001's clearing task in simulation. */
int RunClearCommand(const std::vector<std::string>& args);
extern const char* const kClearUsage;

/** Every subcommand, in the order `tandem --help` lists them. */
const std::vector<Command>& Commands();

}  // namespace tandem::app

#pragma once
/**
 * @file The experiments' JSON documents (the reports' machine-readable half; the tables and
 * plots are the experiment module's): paper 000's run and paper 001's grasp trials.
 */

#include <string>

#include "experiment/grasp_trials.h"
#include "experiment/pick_experiment.h"

namespace tandem::app {

/** Everything as JSON (params, scenes, trials with their pick outcomes, summaries). */
std::string ExperimentToJson(const experiment::ExperimentResult& result);
/** The grasp trials as JSON: counts per condition and each trial's outcome. */
std::string GraspTrialsToJson(const experiment::GraspTrialsResult& result);

}  // namespace tandem::app

#pragma once
/** @file JSON of paper 002's fetch (task/fetch_back.h): for `tandem fetch-back`, the doro
 * experiment's report and the job routes. */

#include <nlohmann/json.hpp>

#include "task/fetch_back.h"

namespace tandem::app {

/** The outcome: status, reason, table, neck, strategy, target and blocker (as segmented), the
 * removal's and the pick's outcomes, lifted, collisions {minor, major}, stages, times. */
nlohmann::json FetchOutcomeJson(const task::FetchOutcome& outcome);

}  // namespace tandem::app

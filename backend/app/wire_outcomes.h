#pragma once
/** @file JSON of the task module's outcomes and the clearing run: the one place they become wire
 * values. */

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/clearing_task.h"
#include "task/compliant_action.h"
#include "task/pick_runner.h"

namespace tandem::app {

/** A pick's outcome: status, lifted, placed, collisions, per-stage status and timings. */
nlohmann::json PickOutcomeJson(const task::PickOutcome& outcome);
/** A drive's outcome: status, reason, method, target and base {x_m, y_m, theta_rad}. */
nlohmann::json DriveOutcomeJson(const task::DriveOutcome& outcome);
/** {minor, major, minor_contacts [{link, body, stage, time_s}], major_objects}: a pick's or a
 * fetch's collisions. */
nlohmann::json CollisionsJson(const std::vector<task::MinorCollision>& minor,
                              const std::vector<std::string>& major);
/** A compliant action's outcome with its phases. */
nlohmann::json CompliantOutcomeJson(const task::CompliantOutcome& outcome);
/** Where a clearing run stands (GET /api/v1/clearing, "clearing" events, `tandem clear`). */
nlohmann::json ClearingStateJson(const ClearingState& state);

}  // namespace tandem::app

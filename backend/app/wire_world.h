#pragma once
/**
 * @file The perceived world's JSON (GET /api/v1/world): the supports with their hull, height
 * and extents, the fitted objects, the occupancy's counts and the last update's timing.
 */

#include <nlohmann/json.hpp>

#include "app/workstation.h"

namespace tandem::app {

nlohmann::json PerceivedWorldJson(const Workstation::PerceivedWorld& world);

}  // namespace tandem::app

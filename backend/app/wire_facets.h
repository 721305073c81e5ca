#pragma once
/** @file JSON of perception's facet sets: `tandem facets`' facets.json and the facet routes. */

#include <nlohmann/json.hpp>

#include "perception/facets.h"

namespace tandem::app {

/** A facet set as JSON (snake_case with unit suffixes): support, timings_ms, facets. */
nlohmann::json FacetSetJson(const perception::FacetSet& set);

}  // namespace tandem::app

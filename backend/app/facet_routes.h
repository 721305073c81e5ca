#pragma once
/**
 * @file The facet routes (paper 001; issue 5, items 5 and 6): facets of a snapshot and their
 * images, and the clearing task. Compliant jobs on a facet or a pixel are job routes
 * (job_routes.h) that resolve through the same FacetService.
 */

#include <memory>
#include <nlohmann/json.hpp>

#include "app/clearing_task.h"
#include "app/facet_service.h"
#include "app/task_names.h"
#include "app/workstation.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "server/http_types.h"

namespace tandem::app {

/**
 * The facet service of a workstation: the table top as the default support and the arm's
 * reach test for simulated scenes; RANSAC's plane and no reach test for recorded frames.
 */
std::shared_ptr<FacetService> MakeFacetService(Workstation& workstation);

/**
 * Registers POST /api/v1/snapshots/{id}/facets, GET /api/v1/facets/{id} and its images
 * (facets.png, labels16.png, edges.png, normals.png, overlay.png, mean_shift.png).
 */
void RegisterFacetRoutes(server::HttpServer& server, std::shared_ptr<FacetService> facets);

/**
 * Registers /api/v1/clearing (GET state, POST start, POST .../stop) over a clearing task;
 * its changes are published as "clearing" events.
 */
void RegisterClearingRoutes(server::HttpServer& server, std::shared_ptr<ClearingTask> clearing);

/** A facet set as the routes show it (the wire format of web/protocol). */
nlohmann::json FacetRecordJson(const FacetRecord& record);

}  // namespace tandem::app

#pragma once
/** @file The /api/v1 selection routes (issue 3, item 3): rectangle + strokes -> mask. */

#include <memory>

#include "app/selection_fit.h"
#include "app/selection_service.h"
#include "app/workstation.h"
#include "server/event_hub.h"
#include "server/http_server.h"

namespace tandem::app {

/**
 * Registers the selection routes on `server` (table in backend/app/README.md) over a
 * SelectionService that looks snapshots up in `workstation` and records into its store's
 * data folder. The service lives as long as the registered handlers (the server).
 * `fit` runs in the background after each segmentation (see FitHook; empty = `fit` is null
 * in answers): answers carry fit {"status": "pending"}, and each finished fit is published on
 * `events` as "selection_fit" {id, snapshot_id, revision, fit} (`events` must outlive the
 * server) and shows in GET /api/v1/selections/{id}.
 * Also registers GET /api/v1/snapshots/{id}/labels16.png (raw label ids, for tests and tools).
 * Returns the service (robot jobs look selections' fits up in it).
 */
std::shared_ptr<SelectionService> RegisterSelectionRoutes(server::HttpServer& server,
                                                          Workstation& workstation,
                                                          server::EventHub& events,
                                                          FitHook fit = {});

}  // namespace tandem::app

#pragma once
/** @file The /api/v1 selection routes (issue 3, item 3): rectangle + strokes -> mask. */

#include "app/selection_fit.h"
#include "app/workstation.h"
#include "server/http_server.h"

namespace tandem::app {

/**
 * Registers the selection routes on `server` (table in backend/app/README.md) over a
 * SelectionService that looks snapshots up in `workstation` and records into its store's
 * data folder. The service lives as long as the registered handlers (the server).
 * `fit` is called after each segmentation (see FitHook); empty = `fit` is null in answers.
 * Also registers GET /api/v1/snapshots/{id}/labels16.png (raw label ids, for tests and tools).
 */
void RegisterSelectionRoutes(server::HttpServer& server, Workstation& workstation,
                             FitHook fit = {});

}  // namespace tandem::app

#pragma once
/**
 * @file The operator's activity log, kept in the store (issue 9, item 8): the page sends the
 * lines it logs and reads the last ones back after a reload.
 *
 *   POST /api/v1/activity {"entries": [{"time_ms", "tone", "text"}, ...]}  -> {"added": n}
 *   GET  /api/v1/activity?limit=N (1..1000, default 200) -> {"entries": [...]}, oldest first
 */

#include "server/http_server.h"
#include "store/store.h"

namespace tandem::app {

/** At most this many lines per POST, and this many characters per line. */
inline constexpr int kMaxActivityEntries = 100;
inline constexpr int kMaxActivityText = 500;

/** Registers the two routes over `store`, which must outlive the server. */
void RegisterActivityRoutes(server::HttpServer& server, store::Store& store);

}  // namespace tandem::app

#pragma once
/**
 * @file What the store keeps of the server's traffic: every answered /api request (StoreHook)
 * and the operator's activity log (issue 9, item 8), which the page sends the lines it logs
 * to and reads back after a reload.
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

/**
 * Writes every answered /api request to the store (table `requests`, and `sessions` for a new
 * session) before the client sees the answer: the server calls the hook inside the handler,
 * so killing the process loses nothing answered. `db` must outlive the server.
 */
server::CompletionHook StoreHook(store::Store& db);

}  // namespace tandem::app

#pragma once
/** @file The app's own tables in the store (module "selection"), see store/migrations.h. */

#include <vector>

#include "store/migrations.h"

namespace tandem::app {

/**
 * Module "selection": v1 creates `selections`, one row per computed revision of a selection
 * (selection id, snapshot id, revision, operation, rect, strokes JSON, mode, status, area,
 * timings JSON). Pass these in StoreParams::migrations; SelectionRecorder also applies them
 * when it opens a data folder whose store was opened without them.
 */
std::vector<store::Migration> SelectionMigrations();

}  // namespace tandem::app

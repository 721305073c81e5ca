#include "app/selection_migrations.h"

namespace tandem::app {
namespace {

constexpr const char* kSelectionV1 = R"sql(
CREATE TABLE selections (
  id INTEGER PRIMARY KEY,
  selection_id TEXT NOT NULL,
  snapshot_id TEXT NOT NULL,
  revision INTEGER NOT NULL,
  operation TEXT NOT NULL,
  time_unix_ms INTEGER NOT NULL,
  rect_json TEXT NOT NULL,
  strokes_json TEXT NOT NULL,
  mode TEXT NOT NULL,
  status TEXT NOT NULL,
  area_px INTEGER NOT NULL,
  timings_json TEXT NOT NULL
);
CREATE INDEX selections_by_selection ON selections(selection_id, revision);
CREATE INDEX selections_by_snapshot ON selections(snapshot_id, time_unix_ms);
)sql";

}  // namespace

std::vector<store::Migration> SelectionMigrations() {
  return {{"selection", 1, "create selections", kSelectionV1}};
}

}  // namespace tandem::app

#pragma once
/** @file The `selections` table: one row per computed revision of a selection. */

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace tandem::app {

/** One row of `selections` (schema in selection_migrations.cc). JSON columns are text. */
struct SelectionRecord {
  std::string selection_id;  ///< "sel-..."
  std::string snapshot_id;
  int revision = 0;       ///< 1 for the start, +1 per operation
  std::string operation;  ///< "start", "stroke", "undo", "redo", "clear", "mode"
  int64_t time_unix_ms = 0;
  std::string rect_json;     ///< {"x", "y", "width", "height"}
  std::string strokes_json;  ///< [{"label", "radius_px", "points"}, ...]
  std::string mode;          ///< "color", "range", "color+range"
  std::string status;        ///< "ok", "empty", "no_background", "cancelled"
  int64_t area_px = 0;
  std::string timings_json;  ///< the answer's timing_ms object
};

/**
 * Writes SelectionRecords into <data_dir>/tandem.sqlite through a store::Table on a store of
 * its own (WAL lets it sit beside the server's). Opening applies SelectionMigrations(), so the
 * table exists even when the server opened its store without them.
 * Thread-safe (the store's one connection under its mutex). Throws std::runtime_error with
 * SQLite's message.
 */
class SelectionRecorder {
 public:
  explicit SelectionRecorder(const std::filesystem::path& data_dir);
  ~SelectionRecorder();
  SelectionRecorder(const SelectionRecorder&) = delete;
  SelectionRecorder& operator=(const SelectionRecorder&) = delete;

  /** Inserts one row; committed when it returns. */
  void Record(const SelectionRecord& record);
  /** Rows of one selection (every selection if empty), oldest first. */
  std::vector<SelectionRecord> List(const std::string& selection_id = "");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::app

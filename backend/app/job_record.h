#pragma once
/**
 * @file The `jobs` table: one row per finished robot job (what was asked, how it ended, the
 * physics outcome), so a user study's picks outlive the server (module "jobs").
 */

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "store/migrations.h"

namespace tandem::app {

/** One row of `jobs`. JSON columns are text. */
struct JobRecord {
  std::string job_id;  ///< the executor's id ("job-0001"; unique within one server run)
  int64_t created_unix_ms = 0, finished_unix_ms = 0;
  std::string object;
  std::string origin;  ///< selection id, "api", ...
  std::string state;   ///< "done", "failed", "cancelled"
  std::string status;  ///< the outcome's status ("success", "grasp_failed", ...), or ""
  bool lifted = false, placed = false;
  int minor_collisions = 0, major_collisions = 0;
  std::string job_json;  ///< the whole job as the routes show it
};

/** Module "jobs": v1 creates `jobs`. */
std::vector<store::Migration> JobMigrations();

/**
 * Writes JobRecords into <data_dir>/tandem.sqlite through a store::Table on a store of its own
 * (opening it applies JobMigrations; WAL lets it sit beside the server's store). Thread-safe.
 * Throws std::runtime_error with SQLite's message.
 */
class JobRecorder {
 public:
  explicit JobRecorder(const std::filesystem::path& data_dir);
  ~JobRecorder();
  JobRecorder(const JobRecorder&) = delete;
  JobRecorder& operator=(const JobRecorder&) = delete;

  /** Inserts one row; committed when it returns. */
  void Record(const JobRecord& record);
  /** Every row, oldest first. */
  std::vector<JobRecord> List();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::app

#include "store/migrations.h"

#include <chrono>
#include <map>
#include <stdexcept>

#include "store/internal_sqlite.h"

namespace tandem::store {
namespace {

constexpr const char* kCoreV1 = R"sql(
CREATE TABLE sessions (
  id TEXT PRIMARY KEY,
  started_unix_ms INTEGER NOT NULL,
  client TEXT NOT NULL DEFAULT '',
  user_agent TEXT NOT NULL DEFAULT ''
);
CREATE TABLE snapshots (
  id TEXT PRIMARY KEY,
  session_id TEXT REFERENCES sessions(id),
  time_unix_ms INTEGER NOT NULL,
  source TEXT NOT NULL,
  width INTEGER NOT NULL CHECK (width > 0),
  height INTEGER NOT NULL CHECK (height > 0),
  intrinsics_json TEXT NOT NULL,
  X_WC_json TEXT NOT NULL,
  files_dir TEXT NOT NULL
);
CREATE INDEX snapshots_by_session ON snapshots(session_id, time_unix_ms);
CREATE TABLE requests (
  id INTEGER PRIMARY KEY,
  session_id TEXT REFERENCES sessions(id),
  time_unix_ms INTEGER NOT NULL,
  method TEXT NOT NULL,
  path TEXT NOT NULL,
  query TEXT NOT NULL DEFAULT '',
  request_body TEXT NOT NULL DEFAULT '',
  request_body_truncated INTEGER NOT NULL DEFAULT 0,
  status INTEGER NOT NULL,
  response_content_type TEXT NOT NULL DEFAULT '',
  response_body TEXT NOT NULL DEFAULT '',
  response_body_truncated INTEGER NOT NULL DEFAULT 0,
  response_size_bytes INTEGER NOT NULL DEFAULT 0,
  duration_ms REAL NOT NULL
);
CREATE INDEX requests_by_session ON requests(session_id, id);
)sql";

int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string Key(const Migration& m) {
  return m.module + "/" + std::to_string(m.version) + " (" + m.name + ")";
}

// Modules named, versions ascending within a module; returns each module's newest version.
std::map<std::string, int> ValidateList(const std::vector<Migration>& migrations) {
  std::map<std::string, int> newest;
  for (const Migration& m : migrations) {
    if (m.module.empty() ||
        m.module.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
      throw std::runtime_error("migration " + Key(m) + ": module must match [a-z0-9_]+");
    }
    auto [it, inserted] = newest.try_emplace(m.module, 0);
    if (m.version <= it->second) {
      throw std::runtime_error("migration " + Key(m) + ": versions of module \"" + m.module +
                               "\" must be >= 1 and strictly ascending (previous " +
                               std::to_string(it->second) + ")");
    }
    it->second = m.version;
  }
  return newest;
}

// A database written by newer code has migrations this code does not know.
void RejectNewerDatabase(internal::Connection& db, const std::map<std::string, int>& newest) {
  internal::Statement max_version(db,
                                  "SELECT MAX(version) FROM schema_migrations WHERE module = ?1");
  for (const auto& [module, version] : newest) {
    max_version.Bind(1, module);
    const int64_t applied = max_version.Step() ? max_version.Int(0) : 0;
    max_version.Reset();
    if (applied > version) {
      std::string message = "database has migration " + module + "/" + std::to_string(applied);
      message += " but this build knows only up to " + module + "/" + std::to_string(version);
      message += " (a newer Tandem wrote it)";
      throw std::runtime_error(message);
    }
  }
}

// Applies one migration inside BEGIN IMMEDIATE, unless another opener already did.
void ApplyOne(internal::Connection& db, internal::Statement& find, internal::Statement& insert,
              const Migration& m) {
  db.Exec("BEGIN IMMEDIATE");
  try {
    find.Bind(1, m.module);
    find.Bind(2, int64_t{m.version});
    const std::optional<std::string> recorded =
        find.Step() ? std::optional<std::string>(find.Text(0)) : std::nullopt;
    find.Reset();
    if (recorded && *recorded != m.name) {
      throw std::runtime_error("migration " + Key(m) + " was applied under the name \"" +
                               *recorded + "\": released migrations must not change");
    }
    if (!recorded) {
      db.Exec(m.sql);
      insert.Bind(1, m.module);
      insert.Bind(2, int64_t{m.version});
      insert.Bind(3, m.name);
      insert.Bind(4, NowUnixMs());
      insert.Run();
    }
    db.Exec("COMMIT");
  } catch (const std::exception& e) {
    sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);  // best effort; report e
    throw std::runtime_error("migration " + Key(m) + " failed, rolled back: " + e.what());
  }
}

}  // namespace

// The operator's activity log (issue 9, item 8): what the page logged, so a reload shows it.
constexpr const char* kCoreV2 = R"sql(
CREATE TABLE activity (
  id INTEGER PRIMARY KEY,
  session_id TEXT,
  time_unix_ms INTEGER NOT NULL,
  tone TEXT NOT NULL,
  text TEXT NOT NULL
);
CREATE INDEX activity_by_time ON activity(time_unix_ms);
)sql";

std::vector<Migration> CoreMigrations() {
  return {{"store", 1, "create sessions, snapshots, requests", kCoreV1},
          {"store", 2, "create activity", kCoreV2}};
}

namespace internal {

void ApplyMigrations(Connection& db, const std::vector<Migration>& migrations) {
  const std::map<std::string, int> newest = ValidateList(migrations);
  db.Exec(
      "CREATE TABLE IF NOT EXISTS schema_migrations ("
      " module TEXT NOT NULL, version INTEGER NOT NULL, name TEXT NOT NULL,"
      " applied_unix_ms INTEGER NOT NULL, PRIMARY KEY (module, version))");
  RejectNewerDatabase(db, newest);
  Statement find(db, "SELECT name FROM schema_migrations WHERE module = ?1 AND version = ?2");
  Statement insert(db,
                   "INSERT INTO schema_migrations (module, version, name, applied_unix_ms) "
                   "VALUES (?1, ?2, ?3, ?4)");
  for (const Migration& m : migrations) {
    ApplyOne(db, find, insert, m);
  }
}

}  // namespace internal
}  // namespace tandem::store

#pragma once
/**
 * @file The persistent record of the workstation: a SQLite database (WAL) in a data folder,
 * holding sessions, snapshot metadata (images as files beside it) and every operator request
 * with its answer and timing, so that a session can be listed and replayed later. Other
 * modules keep their records in it through typed tables (table.h) created by their own
 * migrations (migrations.h); only this module includes sqlite3.h.
 */

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "store/migrations.h"

namespace tandem::store {

class RowTable;
namespace internal {
class Connection;
}  // namespace internal

/** How the store opens its database. */
struct StoreParams {
  /**
   * false: synchronous=NORMAL. In WAL mode a commit is in the OS page cache when it returns, so
   * killing the process loses nothing committed; an OS crash or power loss can lose the last
   * commits. true: synchronous=FULL, which fsyncs the WAL at every commit (survives power loss,
   * ~1 fsync per request).
   */
  bool synchronous_full = false;
  /** How long a statement waits for a lock held by another connection, milliseconds. */
  int busy_timeout_ms = 5000;
  /** Request and response bodies longer than this are cut and flagged truncated, bytes. */
  size_t max_body_bytes = 64 * 1024;
  /** Migrations of other modules, applied after CoreMigrations() (see migrations.h). */
  std::vector<Migration> migrations;
};

/** One operator session (one browser tab's login). */
struct SessionRecord {
  std::string id;  ///< unique, chosen by the server
  int64_t started_unix_ms = 0;
  std::string client;  ///< remote address, e.g. "127.0.0.1:53122"
  std::string user_agent;
};

/** Metadata of one stored snapshot; its files are in data_dir / files_dir. */
struct SnapshotRecord {
  std::string id;                         ///< unique, e.g. "snap-000042"
  std::optional<std::string> session_id;  ///< the session that asked for it, if any
  int64_t time_unix_ms = 0;
  std::string source;  ///< "sim" or "recorded:<path>"
  int width = 0;
  int height = 0;
  std::string intrinsics_json;  ///< {"width", "height", "fx_px", ...}
  std::string X_WC_json;        ///< {"xyz": [..], "quat_wxyz": [..]}
  std::string files_dir;        ///< relative to the data folder, e.g. "snapshots/snap-000042"
};

/** One answered HTTP request. Bodies are stored as given, up to StoreParams::max_body_bytes. */
struct RequestRecord {
  int64_t id = 0;                         ///< assigned by RecordRequest
  std::optional<std::string> session_id;  ///< none for unauthenticated requests
  int64_t time_unix_ms = 0;
  std::string method;  ///< "GET", "POST", ...
  std::string path;    ///< "/api/v1/snapshots"
  std::string query;   ///< raw query string, without '?'
  std::string request_body;
  bool request_body_truncated = false;  ///< set by the store when it cut the body
  int status = 0;
  std::string response_content_type;  ///< e.g. "application/json", "image/jpeg"
  /**
   * The answer's body. Kept only for textual content types (application/json, text/..., and
   * +json types); for any other type only response_size_bytes is kept and this is empty.
   */
  std::string response_body;
  bool response_body_truncated = false;
  int64_t response_size_bytes = 0;  ///< full size; RecordRequest sets it from the body if 0
  double duration_ms = 0;
};

/** One line of the operator's activity log (the page's log, kept across reloads). */
struct ActivityRecord {
  int64_t id = 0;  ///< assigned by RecordActivity
  std::optional<std::string> session_id;
  int64_t time_unix_ms = 0;
  std::string tone;  ///< "info", "ok", "warn", "bad"
  std::string text;
};

/**
 * One page of ListSnapshotPage: the snapshots next to a cursor, in the order they were stored.
 * With `before`, the newest `limit` stored before that snapshot (page back by passing the last
 * id of a page); with `after`, the oldest `limit` stored after it; with neither, the newest.
 */
struct SnapshotPageQuery {
  std::string session_id;             ///< only this session's snapshots; empty: every session
  int limit = 50;                     ///< >= 1
  std::optional<std::string> before;  ///< a snapshot id
  std::optional<std::string> after;   ///< a snapshot id
};

/**
 * The database. Threading: every method may be called from any thread; one connection is
 * shared under a mutex (SQLite serialises writers anyway, and each call is a short
 * transaction). Every method throws std::runtime_error with SQLite's message and the
 * statement when SQLite fails.
 */
class Store {
 public:
  /**
   * Opens (creating them if needed) data_dir and data_dir/tandem.sqlite, sets WAL,
   * synchronous, busy_timeout and foreign keys, and applies pending migrations.
   * Throws std::runtime_error naming the path, or the migration that failed (which is then
   * rolled back, leaving the database at the last good version).
   */
  static std::unique_ptr<Store> Open(const std::filesystem::path& data_dir,
                                     const StoreParams& params = {});
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::filesystem::path& data_dir() const;
  /** data_dir / "snapshots" / id: where the caller writes a snapshot's files. */
  std::filesystem::path SnapshotDir(const std::string& snapshot_id) const;
  /** "snapshots/<id>", the files_dir to record for it. */
  static std::string SnapshotFilesDir(const std::string& snapshot_id);

  /**
   * Inserts a session unless one with this id exists (then the stored one is kept); returns
   * whether it inserted. Idempotent, so a restarted server may record a session again.
   */
  bool RecordSession(const SessionRecord& session);
  /**
   * Inserts a snapshot's metadata. Write its files (SnapshotDir) first: a row then never
   * names missing files. Throws if the id exists or session_id is unknown.
   */
  void RecordSnapshot(const SnapshotRecord& snapshot);
  /**
   * Inserts a request with its answer (bodies truncated as StoreParams says) and returns its
   * id. Committed when it returns: call it before the answer is sent, and a killed process
   * loses no answered request.
   */
  int64_t RecordRequest(const RequestRecord& request);

  /** Inserts activity lines in one transaction; committed when it returns. */
  void RecordActivity(const std::vector<ActivityRecord>& lines);
  /** The newest `limit` activity lines (all sessions), oldest first; none for limit < 1. */
  std::vector<ActivityRecord> ListActivity(int limit = 200);

  /** Sessions, newest first. */
  std::vector<SessionRecord> ListSessions(int limit = 100, int offset = 0);
  /** Requests of a session (all requests if session_id is empty), oldest first. */
  std::vector<RequestRecord> ListRequests(const std::string& session_id, int limit = 100,
                                          int offset = 0);
  /**
   * Snapshots of a session (all if session_id is empty), oldest first by time, from `offset`.
   * A large offset still walks the rows before it: page with ListSnapshotPage instead.
   */
  std::vector<SnapshotRecord> ListSnapshots(const std::string& session_id = "", int limit = 100,
                                            int offset = 0);
  /**
   * One page of snapshots (SnapshotPageQuery), newest first; reads only that page's rows.
   * nullopt when `before` or `after` names no stored snapshot. Throws std::invalid_argument
   * for limit < 1.
   */
  std::optional<std::vector<SnapshotRecord>> ListSnapshotPage(const SnapshotPageQuery& query);
  std::optional<SnapshotRecord> GetSnapshot(const std::string& snapshot_id);
  /** Number of requests recorded (all sessions). */
  int64_t CountRequests();
  /** (module, version) of every applied migration, in the order applied. */
  std::vector<std::pair<std::string, int>> AppliedMigrations();

 private:
  friend class RowTable;  // prepares its statements on the connection, under the mutex
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  internal::Connection& connection();
  std::mutex& mutex();
  std::unique_ptr<Impl> impl_;
};

/**
 * The per-user data folder: $TANDEM_DATA_DIR if set and non-empty, else
 * $XDG_DATA_HOME/tandem, else $HOME/.local/share/tandem. Throws std::runtime_error if none
 * of TANDEM_DATA_DIR, XDG_DATA_HOME, HOME is set.
 */
std::filesystem::path DefaultDataDir();

}  // namespace tandem::store

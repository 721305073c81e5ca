#include "store/store.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "store/internal_sqlite.h"
#include "store/table.h"

namespace tandem::store {
namespace fs = std::filesystem;
using internal::Connection;
using internal::Statement;

namespace {

constexpr const char* kSnapshotColumns =
    "id, session_id, time_unix_ms, source, width, height, intrinsics_json, X_WC_json, files_dir";
constexpr const char* kRequestColumns =
    "id, session_id, time_unix_ms, method, path, query, request_body, request_body_truncated, "
    "status, response_content_type, response_body, response_body_truncated, "
    "response_size_bytes, duration_ms";

std::string Sql(const std::string& head, const char* columns, const std::string& tail) {
  return head + columns + tail;
}

// Cuts text to at most max_bytes without splitting a UTF-8 sequence; true if it cut.
bool Truncate(std::string& text, size_t max_bytes) {
  if (text.size() <= max_bytes) {
    return false;
  }
  size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) {
    --n;
  }
  text.resize(n);
  return true;
}

bool IsTextual(const std::string& content_type) {
  const std::string type = content_type.substr(0, content_type.find(';'));
  return type.starts_with("text/") || type == "application/json" || type.ends_with("+json") ||
         type == "application/x-www-form-urlencoded" || type.empty();
}

Columns<SnapshotRecord> SnapshotColumns() {
  Columns<SnapshotRecord> c("snapshots");
  c.Add("id", &SnapshotRecord::id).Add("session_id", &SnapshotRecord::session_id);
  c.Add("time_unix_ms", &SnapshotRecord::time_unix_ms).Add("source", &SnapshotRecord::source);
  c.Add("width", &SnapshotRecord::width).Add("height", &SnapshotRecord::height);
  c.Add("intrinsics_json", &SnapshotRecord::intrinsics_json);
  c.Add("X_WC_json", &SnapshotRecord::X_WC_json).Add("files_dir", &SnapshotRecord::files_dir);
  return c;
}

Columns<ActivityRecord> ActivityColumns() {
  Columns<ActivityRecord> c("activity");
  c.Add("session_id", &ActivityRecord::session_id);
  c.Add("time_unix_ms", &ActivityRecord::time_unix_ms);
  c.Add("tone", &ActivityRecord::tone).Add("text", &ActivityRecord::text);
  return c;
}

SnapshotRecord ReadSnapshot(const Statement& s) {
  return {s.Text(0),
          s.OptText(1),
          s.Int(2),
          s.Text(3),
          static_cast<int>(s.Int(4)),
          static_cast<int>(s.Int(5)),
          s.Text(6),
          s.Text(7),
          s.Text(8)};
}

RequestRecord ReadRequest(const Statement& s) {
  RequestRecord r;
  r.id = s.Int(0);
  r.session_id = s.OptText(1);
  r.time_unix_ms = s.Int(2);
  r.method = s.Text(3);
  r.path = s.Text(4);
  r.query = s.Text(5);
  r.request_body = s.Text(6);
  r.request_body_truncated = s.Int(7) != 0;
  r.status = static_cast<int>(s.Int(8));
  r.response_content_type = s.Text(9);
  r.response_body = s.Text(10);
  r.response_body_truncated = s.Int(11) != 0;
  r.response_size_bytes = s.Int(12);
  r.duration_ms = s.Real(13);
  return r;
}

void ConfigureConnection(Connection& db, const StoreParams& params) {
  if (params.busy_timeout_ms < 0) {
    throw std::invalid_argument("StoreParams.busy_timeout_ms = " +
                                std::to_string(params.busy_timeout_ms) + " must be >= 0");
  }
  internal::Check(db.get(), sqlite3_busy_timeout(db.get(), params.busy_timeout_ms), "busy_timeout",
                  "sqlite3_busy_timeout");
  Statement wal(db, "PRAGMA journal_mode=WAL");
  const std::string mode = wal.Step() ? wal.Text(0) : "";
  wal.Reset();
  if (mode != "wal") {
    throw std::runtime_error("sqlite: PRAGMA journal_mode=WAL gave \"" + mode +
                             "\" (is the data folder on a filesystem without shared memory?)");
  }
  db.Exec(params.synchronous_full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  db.Exec("PRAGMA foreign_keys=ON");
}

}  // namespace

struct Store::Impl {
  Impl(const fs::path& dir, const StoreParams& p)
      : data_dir(dir),
        params(p),
        db(dir / "tandem.sqlite"),
        insert_session(db,
                       "INSERT INTO sessions (id, started_unix_ms, client, user_agent) "
                       "VALUES (?1, ?2, ?3, ?4) ON CONFLICT (id) DO NOTHING"),
        insert_request(db,
                       "INSERT INTO requests (session_id, time_unix_ms, method, path, query, "
                       "request_body, request_body_truncated, status, "
                       "response_content_type, response_body, response_body_truncated, "
                       "response_size_bytes, duration_ms) VALUES "
                       "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)"),
        list_sessions(db,
                      "SELECT id, started_unix_ms, client, user_agent FROM sessions "
                      "ORDER BY started_unix_ms DESC, id LIMIT ?1 OFFSET ?2"),
        list_requests(db, Sql("SELECT ", kRequestColumns,
                              " FROM requests WHERE (?1 = '' OR session_id = ?1) "
                              "ORDER BY id LIMIT ?2 OFFSET ?3")),
        list_snapshots(db, Sql("SELECT ", kSnapshotColumns,
                               " FROM snapshots WHERE (?1 = '' OR session_id = ?1) "
                               "ORDER BY time_unix_ms, id LIMIT ?2 OFFSET ?3")),
        count_requests(db, "SELECT COUNT(*) FROM requests"),
        list_migrations(db, "SELECT module, version FROM schema_migrations ORDER BY rowid") {}

  fs::path data_dir;
  StoreParams params;
  std::mutex mutex;  // guards the connection and every statement
  Connection db;
  Statement insert_session, insert_request;
  Statement list_sessions, list_requests, list_snapshots, count_requests;
  Statement list_migrations;
  // Built on the Store once it exists; declared last, so finalized before the connection.
  std::unique_ptr<Table<SnapshotRecord>> snapshots;
  std::unique_ptr<Table<ActivityRecord>> activity;
};

// The Impl's statements are prepared against tables the migrations create, so the
// connection is configured and migrated before Impl is built (on a connection of its own).
std::unique_ptr<Store> Store::Open(const fs::path& data_dir, const StoreParams& params) {
  std::error_code ec;
  fs::create_directories(data_dir, ec);
  if (ec) {
    throw std::runtime_error(data_dir.string() + ": cannot create data folder: " + ec.message());
  }
  {
    Connection setup(data_dir / "tandem.sqlite");
    ConfigureConnection(setup, params);
    std::vector<Migration> all = CoreMigrations();
    all.insert(all.end(), params.migrations.begin(), params.migrations.end());
    internal::ApplyMigrations(setup, all);
  }
  auto impl = std::make_unique<Impl>(data_dir, params);
  ConfigureConnection(impl->db, params);
  std::unique_ptr<Store> store(new Store(std::move(impl)));
  store->impl_->snapshots = std::make_unique<Table<SnapshotRecord>>(*store, SnapshotColumns());
  store->impl_->activity = std::make_unique<Table<ActivityRecord>>(*store, ActivityColumns());
  return store;
}

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::~Store() = default;

internal::Connection& Store::connection() { return impl_->db; }
std::mutex& Store::mutex() { return impl_->mutex; }

const fs::path& Store::data_dir() const { return impl_->data_dir; }

std::string Store::SnapshotFilesDir(const std::string& id) { return "snapshots/" + id; }

fs::path Store::SnapshotDir(const std::string& id) const {
  return impl_->data_dir / SnapshotFilesDir(id);
}

bool Store::RecordSession(const SessionRecord& r) {
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->insert_session;
  s.Bind(1, r.id);
  s.Bind(2, r.started_unix_ms);
  s.Bind(3, r.client);
  s.Bind(4, r.user_agent);
  s.Run();
  return sqlite3_changes(impl_->db.get()) > 0;
}

void Store::RecordSnapshot(const SnapshotRecord& r) { impl_->snapshots->Append(r); }

int64_t Store::RecordRequest(const RequestRecord& in) {
  RequestRecord r = in;  // truncation works on a copy, outside the lock
  r.request_body_truncated =
      Truncate(r.request_body, impl_->params.max_body_bytes) || in.request_body_truncated;
  if (r.response_size_bytes == 0) {
    r.response_size_bytes = static_cast<int64_t>(r.response_body.size());
  }
  if (!IsTextual(r.response_content_type)) {
    r.response_body.clear();
  }
  r.response_body_truncated =
      Truncate(r.response_body, impl_->params.max_body_bytes) || in.response_body_truncated;
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->insert_request;
  s.Bind(1, r.session_id);
  s.Bind(2, r.time_unix_ms);
  s.Bind(3, r.method);
  s.Bind(4, r.path);
  s.Bind(5, r.query);
  s.Bind(6, r.request_body);
  s.Bind(7, int64_t{r.request_body_truncated});
  s.Bind(8, int64_t{r.status});
  s.Bind(9, r.response_content_type);
  s.Bind(10, r.response_body);
  s.Bind(11, int64_t{r.response_body_truncated});
  s.Bind(12, r.response_size_bytes);
  s.Bind(13, r.duration_ms);
  s.Run();
  return sqlite3_last_insert_rowid(impl_->db.get());
}

void Store::RecordActivity(const std::vector<ActivityRecord>& lines) {
  impl_->activity->AppendAll(lines);
}

std::vector<ActivityRecord> Store::ListActivity(int limit) {
  if (limit < 1) return {};  // the old statement's LIMIT 0 (and SQLite's negative LIMIT: all)
  RowQuery q;
  q.limit = limit;
  std::vector<ActivityRecord> out;
  for (auto& [id, line] : impl_->activity->List(q)) {
    line.id = id;
    out.push_back(std::move(line));
  }
  return {out.rbegin(), out.rend()};
}

std::vector<SessionRecord> Store::ListSessions(int limit, int offset) {
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->list_sessions;
  s.Bind(1, int64_t{limit});
  s.Bind(2, int64_t{offset});
  std::vector<SessionRecord> out;
  while (s.Step()) {
    out.push_back({s.Text(0), s.Int(1), s.Text(2), s.Text(3)});
  }
  s.Reset();
  return out;
}

std::vector<RequestRecord> Store::ListRequests(const std::string& session_id, int limit,
                                               int offset) {
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->list_requests;
  s.Bind(1, session_id);
  s.Bind(2, int64_t{limit});
  s.Bind(3, int64_t{offset});
  std::vector<RequestRecord> out;
  while (s.Step()) {
    out.push_back(ReadRequest(s));
  }
  s.Reset();
  return out;
}

std::vector<SnapshotRecord> Store::ListSnapshots(const std::string& session_id, int limit,
                                                 int offset) {
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->list_snapshots;
  s.Bind(1, session_id);
  s.Bind(2, int64_t{limit});
  s.Bind(3, int64_t{offset});
  std::vector<SnapshotRecord> out;
  while (s.Step()) {
    out.push_back(ReadSnapshot(s));
  }
  s.Reset();
  return out;
}

std::optional<std::vector<SnapshotRecord>> Store::ListSnapshotPage(const SnapshotPageQuery& q) {
  // A cursor names a snapshot; its row id bounds the page.
  auto row_of = [this](const std::string& id) -> std::optional<int64_t> {
    auto rows = impl_->snapshots->List(RowQuery().Where("id", id).Limit(1));
    return rows.empty() ? std::nullopt : std::optional<int64_t>(rows[0].id);
  };
  RowQuery rq;
  rq.limit = q.limit;
  if (!q.session_id.empty()) rq.where.push_back({"session_id", q.session_id});
  if (q.before) {
    rq.before = row_of(*q.before);
    if (!rq.before) return std::nullopt;
  }
  if (q.after) {
    rq.after = row_of(*q.after);
    if (!rq.after) return std::nullopt;
  }
  rq.oldest_first = q.after && !q.before;  // the page next to `after`, then newest first
  std::vector<SnapshotRecord> out;
  for (auto& stored : impl_->snapshots->List(rq)) out.push_back(std::move(stored.record));
  if (rq.oldest_first) std::reverse(out.begin(), out.end());
  return out;
}

std::optional<SnapshotRecord> Store::GetSnapshot(const std::string& id) {
  auto rows = impl_->snapshots->List(RowQuery().Where("id", id).Limit(1));
  if (rows.empty()) return std::nullopt;
  return std::move(rows[0].record);
}

int64_t Store::CountRequests() {
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->count_requests;
  const int64_t n = s.Step() ? s.Int(0) : 0;
  s.Reset();
  return n;
}

std::vector<std::pair<std::string, int>> Store::AppliedMigrations() {
  std::lock_guard lock(impl_->mutex);
  Statement& s = impl_->list_migrations;
  std::vector<std::pair<std::string, int>> out;
  while (s.Step()) {
    out.emplace_back(s.Text(0), static_cast<int>(s.Int(1)));
  }
  s.Reset();
  return out;
}

fs::path DefaultDataDir() {
  auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v != nullptr ? v : "";
  };
  if (const std::string d = env("TANDEM_DATA_DIR"); !d.empty()) {
    return d;
  }
  if (const std::string d = env("XDG_DATA_HOME"); !d.empty()) {
    return fs::path(d) / "tandem";
  }
  if (const std::string d = env("HOME"); !d.empty()) {
    return fs::path(d) / ".local/share/tandem";
  }
  throw std::runtime_error(
      "DefaultDataDir: none of TANDEM_DATA_DIR, XDG_DATA_HOME, HOME is set; "
      "pass --data-dir");
}

}  // namespace tandem::store

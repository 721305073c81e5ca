#include "app/job_record.h"

#include <sqlite3.h>

#include <mutex>
#include <stdexcept>

#include "store/store.h"

namespace tandem::app {
namespace {

constexpr const char* kJobsV1 = R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  job_id TEXT NOT NULL,
  created_unix_ms INTEGER NOT NULL,
  finished_unix_ms INTEGER NOT NULL,
  object TEXT NOT NULL,
  origin TEXT NOT NULL,
  state TEXT NOT NULL,
  status TEXT NOT NULL,
  lifted INTEGER NOT NULL,
  placed INTEGER NOT NULL,
  minor_collisions INTEGER NOT NULL,
  major_collisions INTEGER NOT NULL,
  job_json TEXT NOT NULL
);
CREATE INDEX jobs_by_time ON jobs(finished_unix_ms);
)sql";

constexpr const char* kInsert =
    "INSERT INTO jobs (job_id, created_unix_ms, finished_unix_ms, object, origin, state, "
    "status, lifted, placed, minor_collisions, major_collisions, job_json) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)";
constexpr const char* kList =
    "SELECT job_id, created_unix_ms, finished_unix_ms, object, origin, state, status, lifted, "
    "placed, minor_collisions, major_collisions, job_json FROM jobs ORDER BY id";

void Check(sqlite3* db, int rc, const std::string& what) {
  if (rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE) return;
  throw std::runtime_error("jobs table: " + what + ": " + sqlite3_errmsg(db) + " (code " +
                           std::to_string(rc) + ")");
}

std::string Text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

void BindText(sqlite3* db, sqlite3_stmt* s, int i, const std::string& v) {
  Check(db, sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT),
        "bind");
}

void BindInt(sqlite3* db, sqlite3_stmt* s, int i, int64_t v) {
  Check(db, sqlite3_bind_int64(s, i, v), "bind");
}

}  // namespace

std::vector<store::Migration> JobMigrations() { return {{"jobs", 1, "create jobs", kJobsV1}}; }

struct JobRecorder::Impl {
  std::mutex mu;
  sqlite3* db = nullptr;
  sqlite3_stmt* insert = nullptr;
  sqlite3_stmt* list = nullptr;
  ~Impl() {
    sqlite3_finalize(insert);
    sqlite3_finalize(list);
    sqlite3_close(db);
  }
};

JobRecorder::JobRecorder(const std::filesystem::path& data_dir) : impl_(std::make_unique<Impl>()) {
  store::StoreParams params;
  params.migrations = JobMigrations();
  store::Store::Open(data_dir, params);  // applies pending migrations, then closes
  const std::string path = (data_dir / "tandem.sqlite").string();
  sqlite3*& db = impl_->db;
  Check(db,
        sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX, nullptr),
        "open " + path);
  Check(db, sqlite3_busy_timeout(db, 5000), "busy_timeout");
  Check(db, sqlite3_exec(db, "PRAGMA synchronous=NORMAL", nullptr, nullptr, nullptr), "pragma");
  Check(db, sqlite3_prepare_v2(db, kInsert, -1, &impl_->insert, nullptr), kInsert);
  Check(db, sqlite3_prepare_v2(db, kList, -1, &impl_->list, nullptr), kList);
}

JobRecorder::~JobRecorder() = default;

void JobRecorder::Record(const JobRecord& r) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  sqlite3* db = impl_->db;
  sqlite3_stmt* s = impl_->insert;
  BindText(db, s, 1, r.job_id);
  BindInt(db, s, 2, r.created_unix_ms);
  BindInt(db, s, 3, r.finished_unix_ms);
  BindText(db, s, 4, r.object);
  BindText(db, s, 5, r.origin);
  BindText(db, s, 6, r.state);
  BindText(db, s, 7, r.status);
  BindInt(db, s, 8, r.lifted ? 1 : 0);
  BindInt(db, s, 9, r.placed ? 1 : 0);
  BindInt(db, s, 10, r.minor_collisions);
  BindInt(db, s, 11, r.major_collisions);
  BindText(db, s, 12, r.job_json);
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  Check(db, rc, kInsert);
}

std::vector<JobRecord> JobRecorder::List() {
  std::lock_guard<std::mutex> lock(impl_->mu);
  sqlite3* db = impl_->db;
  sqlite3_stmt* s = impl_->list;
  std::vector<JobRecord> out;
  int rc = 0;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    JobRecord r;
    r.job_id = Text(s, 0);
    r.created_unix_ms = sqlite3_column_int64(s, 1);
    r.finished_unix_ms = sqlite3_column_int64(s, 2);
    r.object = Text(s, 3);
    r.origin = Text(s, 4);
    r.state = Text(s, 5);
    r.status = Text(s, 6);
    r.lifted = sqlite3_column_int(s, 7) != 0;
    r.placed = sqlite3_column_int(s, 8) != 0;
    r.minor_collisions = sqlite3_column_int(s, 9);
    r.major_collisions = sqlite3_column_int(s, 10);
    r.job_json = Text(s, 11);
    out.push_back(std::move(r));
  }
  sqlite3_reset(s);
  Check(db, rc, kList);
  return out;
}

}  // namespace tandem::app

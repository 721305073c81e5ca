#include "app/selection_record.h"

#include <sqlite3.h>

#include <mutex>
#include <stdexcept>

#include "app/selection_migrations.h"
#include "store/store.h"

namespace tandem::app {
namespace {

void Check(sqlite3* db, int rc, const std::string& what) {
  if (rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE) return;
  throw std::runtime_error("selections table: " + what + ": " + sqlite3_errmsg(db) + " (code " +
                           std::to_string(rc) + ")");
}

constexpr const char* kInsert =
    "INSERT INTO selections (selection_id, snapshot_id, revision, operation, time_unix_ms, "
    "rect_json, strokes_json, mode, status, area_px, timings_json) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)";
constexpr const char* kList =
    "SELECT selection_id, snapshot_id, revision, operation, time_unix_ms, rect_json, "
    "strokes_json, mode, status, area_px, timings_json FROM selections "
    "WHERE (?1 = '' OR selection_id = ?1) ORDER BY id";

std::string Text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

void BindText(sqlite3* db, sqlite3_stmt* s, int i, const std::string& v) {
  Check(db, sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT),
        "bind");
}

}  // namespace

struct SelectionRecorder::Impl {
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

SelectionRecorder::SelectionRecorder(const std::filesystem::path& data_dir)
    : impl_(std::make_unique<Impl>()) {
  store::StoreParams params;
  params.migrations = SelectionMigrations();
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

SelectionRecorder::~SelectionRecorder() = default;

void SelectionRecorder::Record(const SelectionRecord& r) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  sqlite3* db = impl_->db;
  sqlite3_stmt* s = impl_->insert;
  BindText(db, s, 1, r.selection_id);
  BindText(db, s, 2, r.snapshot_id);
  Check(db, sqlite3_bind_int64(s, 3, r.revision), "bind");
  BindText(db, s, 4, r.operation);
  Check(db, sqlite3_bind_int64(s, 5, r.time_unix_ms), "bind");
  BindText(db, s, 6, r.rect_json);
  BindText(db, s, 7, r.strokes_json);
  BindText(db, s, 8, r.mode);
  BindText(db, s, 9, r.status);
  Check(db, sqlite3_bind_int64(s, 10, r.area_px), "bind");
  BindText(db, s, 11, r.timings_json);
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  Check(db, rc, kInsert);
}

std::vector<SelectionRecord> SelectionRecorder::List(const std::string& selection_id) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  sqlite3* db = impl_->db;
  sqlite3_stmt* s = impl_->list;
  BindText(db, s, 1, selection_id);
  std::vector<SelectionRecord> out;
  int rc = 0;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    SelectionRecord r;
    r.selection_id = Text(s, 0);
    r.snapshot_id = Text(s, 1);
    r.revision = sqlite3_column_int(s, 2);
    r.operation = Text(s, 3);
    r.time_unix_ms = sqlite3_column_int64(s, 4);
    r.rect_json = Text(s, 5);
    r.strokes_json = Text(s, 6);
    r.mode = Text(s, 7);
    r.status = Text(s, 8);
    r.area_px = sqlite3_column_int64(s, 9);
    r.timings_json = Text(s, 10);
    out.push_back(std::move(r));
  }
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  Check(db, rc, kList);
  return out;
}

}  // namespace tandem::app

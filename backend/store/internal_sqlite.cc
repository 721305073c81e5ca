#include "store/internal_sqlite.h"

#include <stdexcept>

namespace tandem::store::internal {

void Check(sqlite3* db, int rc, const std::string& what, const std::string& sql) {
  if (rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE) {
    return;
  }
  const char* msg = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  throw std::runtime_error("sqlite " + what + ": " + msg + " (code " + std::to_string(rc) +
                           ") in: " + sql);
}

Connection::Connection(const std::filesystem::path& path) {
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("sqlite open " + path.string() + ": " + msg + " (code " +
                             std::to_string(rc) + ")");
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection::~Connection() { sqlite3_close(db_); }

void Connection::Exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw std::runtime_error("sqlite exec: " + msg + " (code " + std::to_string(rc) +
                             ") in: " + sql);
  }
}

Statement::Statement(const Connection& db, std::string sql) : db_(db.get()), sql_(std::move(sql)) {
  Check(db_, sqlite3_prepare_v3(db_, sql_.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr),
        "prepare", sql_);
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::Bind(int i, int64_t value) {
  Check(db_, sqlite3_bind_int64(stmt_, i, value), "bind #" + std::to_string(i), sql_);
}
void Statement::Bind(int i, double value) {
  Check(db_, sqlite3_bind_double(stmt_, i, value), "bind #" + std::to_string(i), sql_);
}
void Statement::Bind(int i, const std::string& value) {
  Check(db_,
        sqlite3_bind_text(stmt_, i, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT),
        "bind #" + std::to_string(i), sql_);
}
void Statement::Bind(int i, const std::optional<std::string>& value) {
  if (value) {
    Bind(i, *value);
  } else {
    Check(db_, sqlite3_bind_null(stmt_, i), "bind #" + std::to_string(i), sql_);
  }
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) {
    return true;
  }
  if (rc == SQLITE_DONE) {
    return false;
  }
  const std::string msg = sqlite3_errmsg(db_);
  sqlite3_reset(stmt_);
  throw std::runtime_error("sqlite step: " + msg + " (code " + std::to_string(rc) +
                           ") in: " + sql_);
}

void Statement::Run() {
  while (Step()) {
  }
  Reset();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);  // returns the last step's error, already reported by Step()
  sqlite3_clear_bindings(stmt_);
}

int64_t Statement::Int(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::Real(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::Text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  return p != nullptr ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
                      : std::string();
}
int Statement::Type(int col) const { return sqlite3_column_type(stmt_, col); }
std::optional<std::string> Statement::OptText(int col) const {
  if (sqlite3_column_type(stmt_, col) == SQLITE_NULL) {
    return std::nullopt;
  }
  return Text(col);
}

}  // namespace tandem::store::internal

#pragma once
/** @file Thin RAII over sqlite3: a connection and a reusable prepared statement. */

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "store/migrations.h"

namespace tandem::store::internal {

/** Throws std::runtime_error "<what>: <sqlite3_errmsg> (code N) in: <sql>" unless rc is ok. */
void Check(sqlite3* db, int rc, const std::string& what, const std::string& sql);

/** An open database connection; closes it on destruction. */
class Connection {
 public:
  /** Opens or creates the file (read-write). Throws naming the path. */
  explicit Connection(const std::filesystem::path& path);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  sqlite3* get() const { return db_; }
  /** Runs one or more statements without results (sqlite3_exec). */
  void Exec(const std::string& sql);

 private:
  sqlite3* db_ = nullptr;
};

/**
 * A prepared statement, kept for the life of the connection and reset after each use.
 * Bind indices are 1-based as in SQLite. Not thread-safe (the Store's mutex guards it).
 */
class Statement {
 public:
  Statement(const Connection& db, std::string sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, int64_t value);
  void Bind(int i, double value);
  void Bind(int i, const std::string& value);
  void Bind(int i, const std::optional<std::string>& value);  // nullopt -> NULL
  /** Steps once; true if a row is ready, false when done. Throws on error. */
  bool Step();
  /** Steps to completion (for INSERT/UPDATE), then resets. */
  void Run();
  /** Resets and clears bindings, ready for the next use. */
  void Reset();

  int64_t Int(int col) const;
  double Real(int col) const;
  std::string Text(int col) const;
  std::optional<std::string> OptText(int col) const;  // NULL -> nullopt
  /** SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL. */
  int Type(int col) const;

  const std::string& sql() const { return sql_; }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

/**
 * Applies the migrations not yet in schema_migrations (creating that table), each in its own
 * BEGIN IMMEDIATE transaction (re-checked inside it, so concurrent openers apply each once).
 * Throws std::runtime_error for a malformed list, a name that differs from the one recorded
 * for an applied (module, version), a database newer than the code, or a failing script
 * (rolled back).
 */
void ApplyMigrations(Connection& db, const std::vector<Migration>& migrations);

}  // namespace tandem::store::internal

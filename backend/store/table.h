#pragma once
/**
 * @file Typed tables in the store: a module names its record's columns once, then appends
 * records, lists them (newest first, with an equality filter, a limit and an id cursor for
 * paging) and gets one by id, with no SQL and no SQLite in its own code.
 *
 * The table itself is created by the module's migrations (migrations.h), applied when the
 * store opens. A record type is a plain struct; `Columns<R>` maps its members to columns:
 * @code
 *   store::Columns<JobRecord> columns("jobs");
 *   columns.Add("job_id", &JobRecord::job_id).Add("lifted", &JobRecord::lifted);
 *   store::Table<JobRecord> jobs(*db, std::move(columns));
 *   jobs.Append(record);                                        // committed when it returns
 *   auto page = jobs.List(RowQuery().Where("state", "done").Limit(20));  // the newest 20
 *   auto older = jobs.List(RowQuery().Limit(20).Before(page.back().id));  // the next 20
 * @endcode
 *
 * Rows are identified by SQLite's rowid (the `INTEGER PRIMARY KEY` column where the table has
 * one): it ascends in insertion order, and since the store never deletes rows it is never
 * reused, so it is a stable cursor. Threading: as the Store (its mutex guards every
 * statement). A table must be destroyed before its store.
 */

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace tandem::store {

class Store;

/** One stored value: NULL, an integer, a real or text. */
using Value = std::variant<std::monostate, int64_t, double, std::string>;

/** One stored row: its id and its values in the table's column order. */
struct Row {
  int64_t id = 0;
  std::vector<Value> values;
};

/** The filter `column = value` (`column IS NULL` for a NULL value). */
struct Equals {
  std::string column;  ///< one of the table's columns
  Value value;
};

/**
 * Which rows List() returns: those matching every `where`, with id < before and id > after
 * when given, ordered by id, at most `limit` of them taken from the end the order starts at.
 * Newest first + `before` pages back through older rows (pass the last id of a page);
 * oldest first + `after` pages forward.
 */
struct RowQuery {
  std::vector<Equals> where;
  int64_t limit = 100;            ///< >= 1
  std::optional<int64_t> before;  ///< only rows with a smaller id
  std::optional<int64_t> after;   ///< only rows with a larger id
  bool oldest_first = false;      ///< false: newest (largest id) first

  // Chainable setters: List(RowQuery().Where("state", "done").Limit(20)).
  RowQuery& Where(std::string column, Value value) {
    where.push_back({std::move(column), std::move(value)});
    return *this;
  }
  RowQuery& Limit(int64_t n) {
    limit = n;
    return *this;
  }
  RowQuery& Before(int64_t id) {
    before = id;
    return *this;
  }
  RowQuery& After(int64_t id) {
    after = id;
    return *this;
  }
  RowQuery& OldestFirst() {
    oldest_first = true;
    return *this;
  }
};

/**
 * The untyped table under Table<R>: rows as Values in column order. Statements are prepared
 * on the store's connection and kept. Every method throws std::runtime_error with SQLite's
 * message and the statement when SQLite fails, std::invalid_argument for a malformed query.
 */
class RowTable {
 public:
  /**
   * `table` and `columns` must be SQL identifiers ([A-Za-z_][A-Za-z0-9_]*; std::invalid_argument
   * otherwise). Throws std::runtime_error (SQLite's "no such table/column") when the schema
   * lacks them: the module's migrations create them.
   */
  RowTable(Store& store, std::string table, std::vector<std::string> columns);
  ~RowTable();
  RowTable(const RowTable&) = delete;
  RowTable& operator=(const RowTable&) = delete;

  const std::string& name() const;
  const std::vector<std::string>& columns() const;

  /** Inserts one row (one value per column) and returns its id; committed when it returns. */
  int64_t Append(const std::vector<Value>& values);
  /** Inserts rows in one transaction (all or none); returns their ids in order. */
  std::vector<int64_t> AppendAll(const std::vector<std::vector<Value>>& rows);
  /** The rows the query selects (see RowQuery). */
  std::vector<Row> List(const RowQuery& query = {});
  /** The row with this id, or nullopt. */
  std::optional<Row> Get(int64_t id);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace internal {
// Conversions between record members and stored values. Decode throws std::runtime_error
// naming `where` (table.column) when the stored type does not fit the member; NULL reads as
// the member's default (an empty string, 0, false, nullopt).
Value Encode(const std::string& v);
Value Encode(const std::optional<std::string>& v);
Value Encode(int64_t v);
Value Encode(int v);
Value Encode(bool v);
Value Encode(double v);
void Decode(const Value& v, std::string& out, const std::string& where);
void Decode(const Value& v, std::optional<std::string>& out, const std::string& where);
void Decode(const Value& v, int64_t& out, const std::string& where);
void Decode(const Value& v, int& out, const std::string& where);
void Decode(const Value& v, bool& out, const std::string& where);
void Decode(const Value& v, double& out, const std::string& where);
}  // namespace internal

/**
 * How record R maps to a table's columns. Members may be std::string,
 * std::optional<std::string> (NULL when empty), int64_t, int, bool (stored 0/1) or double.
 */
template <typename R>
class Columns {
 public:
  explicit Columns(std::string table) : table_(std::move(table)) {}

  /** Maps column `name` to `member`; the order of Add calls is the column order. */
  template <typename T>
  Columns& Add(std::string name, T R::*member) {
    const std::string where = table_ + "." + name;
    names_.push_back(std::move(name));
    encode_.push_back([member](const R& r) { return internal::Encode(r.*member); });
    decode_.push_back(
        [member, where](const Value& v, R& r) { internal::Decode(v, r.*member, where); });
    return *this;
  }

  const std::string& table() const { return table_; }
  const std::vector<std::string>& names() const { return names_; }
  std::vector<Value> Encode(const R& record) const {
    std::vector<Value> out;
    out.reserve(encode_.size());
    for (const auto& e : encode_) out.push_back(e(record));
    return out;
  }
  R Decode(const std::vector<Value>& values) const {
    R record{};
    for (size_t i = 0; i < decode_.size() && i < values.size(); ++i) decode_[i](values[i], record);
    return record;
  }

 private:
  std::string table_;
  std::vector<std::string> names_;
  std::vector<std::function<Value(const R&)>> encode_;
  std::vector<std::function<void(const Value&, R&)>> decode_;
};

/** A record with the id of its row. */
template <typename R>
struct Stored {
  int64_t id = 0;
  R record;
};

/** A table of records R (see the file comment); thread-safe as the Store. */
template <typename R>
class Table {
 public:
  /** Throws as RowTable's constructor. `store` must outlive the table. */
  Table(Store& store, Columns<R> columns)
      : columns_(std::move(columns)), rows_(store, columns_.table(), columns_.names()) {}

  /** Inserts the record and returns its row's id; committed when it returns. */
  int64_t Append(const R& record) { return rows_.Append(columns_.Encode(record)); }
  /** Inserts records in one transaction (all or none); returns their ids. */
  std::vector<int64_t> AppendAll(const std::vector<R>& records) {
    std::vector<std::vector<Value>> rows;
    rows.reserve(records.size());
    for (const R& r : records) rows.push_back(columns_.Encode(r));
    return rows_.AppendAll(rows);
  }
  /** The records the query selects (see RowQuery), with their ids. */
  std::vector<Stored<R>> List(const RowQuery& query = {}) {
    std::vector<Stored<R>> out;
    for (Row& row : rows_.List(query)) out.push_back({row.id, columns_.Decode(row.values)});
    return out;
  }
  /** The record in row `id`, or nullopt. */
  std::optional<Stored<R>> Get(int64_t id) {
    std::optional<Row> row = rows_.Get(id);
    if (!row) return std::nullopt;
    return Stored<R>{row->id, columns_.Decode(row->values)};
  }

  RowTable& rows() { return rows_; }

 private:
  Columns<R> columns_;
  RowTable rows_;
};

}  // namespace tandem::store

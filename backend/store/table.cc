#include "store/table.h"

#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include "store/internal_sqlite.h"
#include "store/store.h"

namespace tandem::store {
namespace {

using internal::Statement;

bool IsIdentifier(const std::string& name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  return name.find_first_not_of(
             "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") ==
         std::string::npos;
}

void BindValue(Statement& s, int i, const Value& v) {
  if (const auto* n = std::get_if<int64_t>(&v)) {
    s.Bind(i, *n);
  } else if (const auto* d = std::get_if<double>(&v)) {
    s.Bind(i, *d);
  } else if (const auto* t = std::get_if<std::string>(&v)) {
    s.Bind(i, *t);
  } else {
    s.Bind(i, std::optional<std::string>());  // NULL
  }
}

Value ReadValue(const Statement& s, int col) {
  switch (s.Type(col)) {
    case SQLITE_NULL:
      return std::monostate{};
    case SQLITE_INTEGER:
      return s.Int(col);
    case SQLITE_FLOAT:
      return s.Real(col);
    default:  // TEXT, BLOB
      return s.Text(col);
  }
}

const char* TypeName(const Value& v) {
  static const char* const kNames[] = {"NULL", "integer", "real", "text"};
  return kNames[v.index()];
}

[[noreturn]] void Mismatch(const Value& v, const char* expected, const std::string& where) {
  throw std::runtime_error(where + ": stored " + TypeName(v) + " where " + expected +
                           " was expected");
}

}  // namespace

struct RowTable::Impl {
  // The store's connection and the mutex that guards it and every statement on it.
  internal::Connection* db = nullptr;
  std::mutex* mutex = nullptr;
  std::string name;
  std::vector<std::string> columns;
  std::string select;  // "SELECT rowid, <columns> FROM <name>"
  std::unique_ptr<Statement> insert, get;
  // One statement per query shape (filter columns, NULLs, cursors, order); a handful per table.
  std::map<std::string, std::unique_ptr<Statement>> lists;

  Statement& ListStatement(const std::string& sql) {
    auto& s = lists[sql];
    if (!s) s = std::make_unique<Statement>(*db, sql);
    return *s;
  }
  int64_t InsertLocked(const std::vector<Value>& values);
  void CheckQuery(const RowQuery& q) const;
};

int64_t RowTable::Impl::InsertLocked(const std::vector<Value>& values) {
  if (values.size() != columns.size()) {
    throw std::invalid_argument(name + ": a row has " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns.size()) + " columns");
  }
  for (size_t i = 0; i < values.size(); ++i) BindValue(*insert, static_cast<int>(i) + 1, values[i]);
  insert->Run();
  return sqlite3_last_insert_rowid(db->get());
}

void RowTable::Impl::CheckQuery(const RowQuery& q) const {
  if (q.limit < 1) {
    throw std::invalid_argument(name + ": RowQuery.limit = " + std::to_string(q.limit) +
                                " must be >= 1");
  }
  for (const Equals& e : q.where) {
    bool known = false;
    for (const std::string& c : columns) known = known || c == e.column;
    if (!known) {
      throw std::invalid_argument(name + ": RowQuery.where names no column '" + e.column + "'");
    }
  }
}

RowTable::RowTable(Store& store, std::string table, std::vector<std::string> columns)
    : impl_(std::make_unique<Impl>()) {
  if (!IsIdentifier(table))
    throw std::invalid_argument("table name '" + table + "' is not [A-Za-z_][A-Za-z0-9_]*");
  if (columns.empty()) throw std::invalid_argument("table " + table + ": no columns");
  std::string names, params;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (!IsIdentifier(columns[i])) {
      throw std::invalid_argument("table " + table + ": column name '" + columns[i] +
                                  "' is not [A-Za-z_][A-Za-z0-9_]*");
    }
    names += (i ? ", " : "") + columns[i];
    params += (i ? ", ?" : "?") + std::to_string(i + 1);
  }
  Impl& m = *impl_;
  m.db = &store.connection();
  m.mutex = &store.mutex();
  m.name = std::move(table);
  m.columns = std::move(columns);
  m.select = "SELECT rowid, " + names + " FROM " + m.name;
  std::lock_guard lock(*m.mutex);
  m.insert = std::make_unique<Statement>(
      *m.db, "INSERT INTO " + m.name + " (" + names + ") VALUES (" + params + ")");
  m.get = std::make_unique<Statement>(*m.db, m.select + " WHERE rowid = ?1");
}

RowTable::~RowTable() {
  if (!impl_) return;
  // Statements are finalized under the store's lock: another thread may be using the connection.
  std::lock_guard lock(*impl_->mutex);
  impl_->insert.reset();
  impl_->get.reset();
  impl_->lists.clear();
}

const std::string& RowTable::name() const { return impl_->name; }
const std::vector<std::string>& RowTable::columns() const { return impl_->columns; }

int64_t RowTable::Append(const std::vector<Value>& values) {
  std::lock_guard lock(*impl_->mutex);
  return impl_->InsertLocked(values);
}

std::vector<int64_t> RowTable::AppendAll(const std::vector<std::vector<Value>>& rows) {
  std::lock_guard lock(*impl_->mutex);
  internal::Connection& db = *impl_->db;
  std::vector<int64_t> ids;
  ids.reserve(rows.size());
  db.Exec("BEGIN");
  try {
    for (const auto& values : rows) ids.push_back(impl_->InsertLocked(values));
    db.Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);  // best effort; rethrow
    throw;
  }
  return ids;
}

std::vector<Row> RowTable::List(const RowQuery& q) {
  impl_->CheckQuery(q);
  // The SQL names only the table's own columns (checked above); values are all bound.
  std::string sql = impl_->select;
  std::vector<const Value*> binds;
  const char* joiner = " WHERE ";
  for (const Equals& e : q.where) {
    sql += joiner + e.column;
    if (std::holds_alternative<std::monostate>(e.value)) {
      sql += " IS NULL";
    } else {
      binds.push_back(&e.value);
      sql += " = ?" + std::to_string(binds.size());
    }
    joiner = " AND ";
  }
  const Value before = q.before ? Value(*q.before) : Value();
  const Value after = q.after ? Value(*q.after) : Value();
  if (q.before) {
    binds.push_back(&before);
    sql += joiner + std::string("rowid < ?") + std::to_string(binds.size());
    joiner = " AND ";
  }
  if (q.after) {
    binds.push_back(&after);
    sql += joiner + std::string("rowid > ?") + std::to_string(binds.size());
  }
  const Value limit(q.limit);
  binds.push_back(&limit);
  sql += std::string(" ORDER BY rowid ") + (q.oldest_first ? "ASC" : "DESC") + " LIMIT ?" +
         std::to_string(binds.size());

  std::lock_guard lock(*impl_->mutex);
  Statement& s = impl_->ListStatement(sql);
  for (size_t i = 0; i < binds.size(); ++i) BindValue(s, static_cast<int>(i) + 1, *binds[i]);
  std::vector<Row> out;
  const int n = static_cast<int>(impl_->columns.size());
  try {
    while (s.Step()) {
      Row row{s.Int(0), {}};
      row.values.reserve(static_cast<size_t>(n));
      for (int c = 1; c <= n; ++c) row.values.push_back(ReadValue(s, c));
      out.push_back(std::move(row));
    }
  } catch (...) {
    s.Reset();
    throw;
  }
  s.Reset();
  return out;
}

std::optional<Row> RowTable::Get(int64_t id) {
  std::lock_guard lock(*impl_->mutex);
  Statement& s = *impl_->get;
  s.Bind(1, id);
  std::optional<Row> out;
  if (s.Step()) {
    out = Row{s.Int(0), {}};
    for (int c = 1; c <= static_cast<int>(impl_->columns.size()); ++c) {
      out->values.push_back(ReadValue(s, c));
    }
  }
  s.Reset();
  return out;
}

namespace internal {

Value Encode(const std::string& v) { return v; }
Value Encode(const std::optional<std::string>& v) { return v ? Value(*v) : Value(); }
Value Encode(int64_t v) { return v; }
Value Encode(int v) { return int64_t{v}; }
Value Encode(bool v) { return int64_t{v ? 1 : 0}; }
Value Encode(double v) { return v; }

void Decode(const Value& v, std::string& out, const std::string& where) {
  if (std::holds_alternative<std::monostate>(v)) {
    out.clear();
  } else if (const auto* t = std::get_if<std::string>(&v)) {
    out = *t;
  } else {
    Mismatch(v, "text", where);
  }
}

void Decode(const Value& v, std::optional<std::string>& out, const std::string& where) {
  if (std::holds_alternative<std::monostate>(v)) {
    out.reset();
  } else {
    Decode(v, out.emplace(), where);
  }
}

void Decode(const Value& v, int64_t& out, const std::string& where) {
  if (std::holds_alternative<std::monostate>(v)) {
    out = 0;
  } else if (const auto* n = std::get_if<int64_t>(&v)) {
    out = *n;
  } else {
    Mismatch(v, "integer", where);
  }
}

void Decode(const Value& v, int& out, const std::string& where) {
  int64_t n = 0;
  Decode(v, n, where);
  if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()) {
    throw std::runtime_error(where + ": stored " + std::to_string(n) + " does not fit an int");
  }
  out = static_cast<int>(n);
}

void Decode(const Value& v, bool& out, const std::string& where) {
  int64_t n = 0;
  Decode(v, n, where);
  out = n != 0;
}

void Decode(const Value& v, double& out, const std::string& where) {
  if (std::holds_alternative<std::monostate>(v)) {
    out = 0;
  } else if (const auto* d = std::get_if<double>(&v)) {
    out = *d;
  } else if (const auto* n = std::get_if<int64_t>(&v)) {
    out = static_cast<double>(*n);  // a REAL column may hand back a whole number as integer
  } else {
    Mismatch(v, "real", where);
  }
}

}  // namespace internal
}  // namespace tandem::store

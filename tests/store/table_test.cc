// store::Table: append, list (filter, limit, newest first), paging by id cursor, get by id,
// persistence across reopening, a module's migrations applied once, and a database written by
// an older build (raw SQLite, as the recorders wrote it before the table API) still read.
#include "store/table.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>

#include "../test_utilities/errors.h"
#include "../test_utilities/temp_dir.h"
#include "store/store.h"

namespace tandem::store {
namespace {
namespace fs = std::filesystem;

using TempDir = tandem::testing::ScopedTempDir;

using tandem::testing::ErrorOf;

// A module's record, with every member type the table maps.
struct Pick {
  std::string object;
  std::optional<std::string> session_id;
  int64_t time_unix_ms = 0;
  int attempts = 0;
  bool lifted = false;
  double score = 0;
};

bool operator==(const Pick& a, const Pick& b) {
  return a.object == b.object && a.session_id == b.session_id && a.time_unix_ms == b.time_unix_ms &&
         a.attempts == b.attempts && a.lifted == b.lifted && a.score == b.score;
}

constexpr const char* kPicksV1 = R"sql(
CREATE TABLE picks (
  id INTEGER PRIMARY KEY,
  object TEXT NOT NULL,
  session_id TEXT,
  time_unix_ms INTEGER NOT NULL,
  attempts INTEGER NOT NULL,
  lifted INTEGER NOT NULL,
  score REAL NOT NULL
);
CREATE INDEX picks_by_object ON picks(object);
)sql";

std::vector<Migration> PickMigrations() { return {{"picks", 1, "create picks", kPicksV1}}; }

Columns<Pick> PickColumns() {
  Columns<Pick> c("picks");
  c.Add("object", &Pick::object).Add("session_id", &Pick::session_id);
  c.Add("time_unix_ms", &Pick::time_unix_ms).Add("attempts", &Pick::attempts);
  c.Add("lifted", &Pick::lifted).Add("score", &Pick::score);
  return c;
}

std::unique_ptr<Store> OpenWithPicks(const fs::path& dir) {
  StoreParams params;
  params.migrations = PickMigrations();
  return Store::Open(dir, params);
}

Pick MakePick(int i) {
  return {i % 2 ? "soup_can" : "red_glass",
          i % 3 ? std::optional<std::string>("s" + std::to_string(i % 3)) : std::nullopt,
          1700000000000 + i,
          i,
          i % 2 == 1,
          0.25 * i};
}

std::vector<int> Attempts(const std::vector<Stored<Pick>>& rows) {
  std::vector<int> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r.record.attempts);
  return out;
}

TEST(Table, AppendThenListFiltersLimitsNewestFirst) {
  TempDir dir;
  auto db = OpenWithPicks(dir.path());
  Table<Pick> picks(*db, PickColumns());
  std::vector<int64_t> ids;
  ids.reserve(10);
  for (int i = 0; i < 10; ++i) ids.push_back(picks.Append(MakePick(i)));
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));

  const auto all = picks.List();
  ASSERT_EQ(all.size(), 10u);
  EXPECT_EQ(all[0].id, ids[9]);  // newest first
  EXPECT_EQ(all[0].record, MakePick(9));
  EXPECT_EQ(all[9].record, MakePick(0));

  EXPECT_EQ(Attempts(picks.List(RowQuery().Limit(3))), (std::vector<int>{9, 8, 7}));
  EXPECT_EQ(Attempts(picks.List(RowQuery().Limit(3).OldestFirst())), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(Attempts(picks.List(RowQuery().Where("object", "soup_can"))),
            (std::vector<int>{9, 7, 5, 3, 1}));
  EXPECT_EQ(Attempts(picks.List(RowQuery().Where("object", "soup_can").Where("session_id", "s1"))),
            (std::vector<int>{7, 1}));
  EXPECT_EQ(Attempts(picks.List(RowQuery().Where("session_id", Value()))),  // IS NULL
            (std::vector<int>{9, 6, 3, 0}));
  EXPECT_EQ(Attempts(picks.List(RowQuery().Where("lifted", int64_t{1}).Limit(2))),
            (std::vector<int>{9, 7}));

  const auto got = picks.Get(ids[4]);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->record, MakePick(4));
  EXPECT_FALSE(picks.Get(ids[9] + 100).has_value());
}

// Newest first + before pages back; oldest first + after pages forward; each row once.
TEST(Table, PagesWithBeforeAndAfterCursors) {
  TempDir dir;
  auto db = OpenWithPicks(dir.path());
  Table<Pick> picks(*db, PickColumns());
  for (int i = 0; i < 10; ++i) picks.Append(MakePick(i));

  std::vector<int> back;
  RowQuery q = RowQuery().Limit(3);
  for (;;) {
    const auto page = picks.List(q);
    if (page.empty()) break;
    EXPECT_LE(page.size(), 3u);
    for (int a : Attempts(page)) back.push_back(a);
    q.before = page.back().id;
  }
  EXPECT_EQ(back, (std::vector<int>{9, 8, 7, 6, 5, 4, 3, 2, 1, 0}));

  std::vector<int> forward;
  RowQuery f = RowQuery().Limit(4).OldestFirst();
  for (;;) {
    const auto page = picks.List(f);
    if (page.empty()) break;
    for (int a : Attempts(page)) forward.push_back(a);
    f.after = page.back().id;
  }
  EXPECT_EQ(forward, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));

  // Both cursors: the rows between them; a filter pages the same way.
  const auto all = picks.List(RowQuery().OldestFirst());
  EXPECT_EQ(Attempts(picks.List(RowQuery().Before(all[7].id).After(all[2].id))),
            (std::vector<int>{6, 5, 4, 3}));
  EXPECT_EQ(
      Attempts(picks.List(RowQuery().Where("object", "red_glass").Limit(2).Before(all[6].id))),
      (std::vector<int>{4, 2}));
}

TEST(Table, RowsPersistAcrossReopening) {
  TempDir dir;
  int64_t id = 0;
  {
    auto db = OpenWithPicks(dir.path());
    Table<Pick> picks(*db, PickColumns());
    id = picks.Append(MakePick(5));
    picks.AppendAll({MakePick(6), MakePick(7)});
  }
  auto db = OpenWithPicks(dir.path());
  Table<Pick> picks(*db, PickColumns());
  ASSERT_TRUE(picks.Get(id).has_value());
  EXPECT_EQ(picks.Get(id)->record, MakePick(5));
  EXPECT_EQ(Attempts(picks.List()), (std::vector<int>{7, 6, 5}));
  EXPECT_GT(picks.Append(MakePick(8)), id + 2);  // ids keep ascending after reopening
}

// A module's migrations run once however often the store opens; a later version alters the
// table and the rows written before it are still read.
TEST(Table, ModuleMigrationRunsOnceAndALaterVersionKeepsOldRows) {
  TempDir dir;
  std::vector<Migration> v1 = PickMigrations();
  v1[0].sql +=
      "INSERT INTO picks (object, time_unix_ms, attempts, lifted, score) "
      "VALUES ('seed', 0, 0, 0, 0);";
  for (int i = 0; i < 3; ++i) {
    StoreParams params;
    params.migrations = v1;
    auto db = Store::Open(dir.path(), params);
    Table<Pick> picks(*db, PickColumns());
    EXPECT_EQ(picks.List(RowQuery().Where("object", "seed")).size(), 1u) << "open " << i;
    if (i == 0) picks.Append(MakePick(1));
  }
  struct Tagged {  // Pick's NOT NULL columns and the new one
    std::string object;
    int64_t time_unix_ms = 0;
    int attempts = 0;
    bool lifted = false;
    double score = 0;
    std::string tag;
  };
  std::vector<Migration> v2 = v1;
  v2.push_back({"picks", 2, "add tag", "ALTER TABLE picks ADD COLUMN tag TEXT;"});
  StoreParams params;
  params.migrations = v2;
  auto db = Store::Open(dir.path(), params);
  int applied = 0;
  for (const auto& [module, version] : db->AppliedMigrations()) applied += module == "picks";
  EXPECT_EQ(applied, 2);
  Columns<Tagged> columns("picks");
  columns.Add("object", &Tagged::object).Add("time_unix_ms", &Tagged::time_unix_ms);
  columns.Add("attempts", &Tagged::attempts).Add("lifted", &Tagged::lifted);
  columns.Add("score", &Tagged::score).Add("tag", &Tagged::tag);
  Table<Tagged> tagged(*db, std::move(columns));
  tagged.Append({"coffee_cup", 7, 1, true, 0.5, "new"});
  const auto rows = tagged.List(RowQuery().OldestFirst());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].record.object, "soup_can");
  EXPECT_EQ(rows[1].record.tag, "");  // NULL in a row from before v2
  EXPECT_EQ(rows[2].record.tag, "new");
}

// What an older build left: the same schema and migration record, rows inserted with raw
// SQLite (as job_record.cc did before the table API). The table reads them and appends after.
TEST(Table, ReadsADatabaseAnOlderBuildWrote) {
  TempDir dir;
  OpenWithPicks(dir.path());  // schema + schema_migrations, as the older build's Open made them
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "tandem.sqlite").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw,
                         "INSERT INTO picks (object, session_id, time_unix_ms, attempts, lifted, "
                         "score) VALUES ('old_bowl', NULL, 5, 2, 1, 0.5), "
                         "('old_cup', 's9', 6, 3, 0, 1);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  auto db = OpenWithPicks(dir.path());
  Table<Pick> picks(*db, PickColumns());
  picks.Append(MakePick(4));
  const auto rows = picks.List(RowQuery().OldestFirst());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].record, (Pick{"old_bowl", std::nullopt, 5, 2, true, 0.5}));
  EXPECT_EQ(rows[1].record, (Pick{"old_cup", "s9", 6, 3, false, 1.0}));  // REAL read from 1
  EXPECT_EQ(rows[2].record, MakePick(4));
}

TEST(Table, MistakesAreNamed) {
  TempDir dir;
  auto db = OpenWithPicks(dir.path());
  Table<Pick> picks(*db, PickColumns());
  EXPECT_NE(ErrorOf([&] { picks.List(RowQuery().Where("colour", "red")); }).find("colour"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { picks.List(RowQuery().Limit(0)); }).find("limit = 0"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { RowTable t(*db, "nope", {"a"}); }).find("no such table"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf([&] { RowTable t(*db, "picks", {"a; DROP TABLE picks"}); }).find("is not [A-Za-z_]"),
      std::string::npos);
  EXPECT_NE(ErrorOf([&] { picks.rows().Append({Value("x")}); }).find("1 values for 6 columns"),
            std::string::npos);
  // A stored type that does not fit the member names table.column.
  picks.rows().Append(
      {Value("mug"), Value(), Value(int64_t{1}), Value("three"), Value(int64_t{0}), Value(0.0)});
  const std::string e = ErrorOf([&] { picks.List(); });
  EXPECT_NE(e.find("picks.attempts"), std::string::npos) << e;
  // AppendAll is all or none: a NOT NULL violation in the second row keeps the first out.
  const size_t stored = picks.rows().List(RowQuery().Limit(1000)).size();
  const std::vector<Value> good = {Value("cup"),      Value(),           Value(int64_t{2}),
                                   Value(int64_t{1}), Value(int64_t{0}), Value(0.5)};
  std::vector<Value> null_object = good;
  null_object[0] = Value();
  const std::string nn = ErrorOf([&] { picks.rows().AppendAll({good, null_object}); });
  EXPECT_NE(nn.find("NOT NULL"), std::string::npos) << nn;
  EXPECT_EQ(picks.rows().List(RowQuery().Limit(1000)).size(), stored);
}

// Tables share the store's one connection and mutex with its own statements.
TEST(Table, ConcurrentAppendsBesideTheStore) {
  TempDir dir;
  auto db = OpenWithPicks(dir.path());
  Table<Pick> picks(*db, PickColumns());
  constexpr int kThreads = 4, kEach = 100;
  std::vector<std::vector<int64_t>> ids(kThreads);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        ids[t].push_back(picks.Append(MakePick(t * kEach + i)));
        if (i % 10 == 0) {
          picks.List(RowQuery().Where("object", "soup_can").Limit(5));
          db->RecordActivity({{0, std::nullopt, i, "info", "t" + std::to_string(t)}});
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  std::set<int64_t> all;
  for (const auto& v : ids) all.insert(v.begin(), v.end());
  EXPECT_EQ(all.size(), static_cast<size_t>(kThreads * kEach));
  EXPECT_EQ(picks.List(RowQuery().Limit(10000)).size(), static_cast<size_t>(kThreads * kEach));
  EXPECT_EQ(db->ListActivity(1000).size(), static_cast<size_t>(kThreads * kEach / 10));
}

}  // namespace
}  // namespace tandem::store

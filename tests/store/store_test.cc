#include "store/store.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "../test_utilities/errors.h"
#include "../test_utilities/temp_dir.h"

namespace tandem::store {
namespace {
namespace fs = std::filesystem;

using TempDir = tandem::testing::ScopedTempDir;

using tandem::testing::ErrorOf;

// Reads one PRAGMA of the database file through a separate, raw connection.
std::string Pragma(const fs::path& db_path, const std::string& name) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, ("PRAGMA " + name).c_str(), -1, &stmt, nullptr), SQLITE_OK);
  std::string value;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    value = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

RequestRecord Request(const std::string& session, int i) {
  RequestRecord r;
  r.session_id = session;
  r.time_unix_ms = 1700000000000 + i;
  r.method = "POST";
  r.path = "/api/v1/snapshots";
  r.query = "n=" + std::to_string(i);
  r.request_body = R"({"scene":"default"})";
  r.status = 200;
  r.response_content_type = "application/json";
  r.response_body = R"({"id":"snap-)" + std::to_string(i) + R"("})";
  r.duration_ms = 1.25;
  return r;
}

TEST(Store, OpenTwiceIsIdempotentAndUsesWal) {
  TempDir dir;
  const fs::path data = dir.path() / "nested" / "data";
  {
    auto store = Store::Open(data);
    store->RecordSession({"s1", 1, "127.0.0.1:1", "test"});
  }
  auto store = Store::Open(data);
  const auto applied = store->AppliedMigrations();
  ASSERT_EQ(applied.size(), 2u);
  EXPECT_EQ(applied[0], std::make_pair(std::string("store"), 1));
  EXPECT_EQ(applied[1], std::make_pair(std::string("store"), 2));
  EXPECT_EQ(store->ListSessions().size(), 1u);
  EXPECT_EQ(Pragma(data / "tandem.sqlite", "journal_mode"), "wal");
  EXPECT_EQ(store->SnapshotDir("snap-1"), data / "snapshots/snap-1");
}

// How a later module adds tables: its own (module, version) list passed at Open.
TEST(Store, ModuleMigrationsApplyOnceInOrder) {
  TempDir dir;
  StoreParams params;
  params.migrations = {
      {"grasp", 1, "create examples", "CREATE TABLE grasp_examples (id INTEGER PRIMARY KEY);"},
      {"grasp", 2, "add score", "ALTER TABLE grasp_examples ADD COLUMN score REAL;"}};
  Store::Open(dir.path(), params);
  auto store = Store::Open(dir.path(), params);  // again: nothing re-applied (ALTER would fail)
  const auto applied = store->AppliedMigrations();
  ASSERT_EQ(applied.size(), 4u);
  EXPECT_EQ(applied[3], std::make_pair(std::string("grasp"), 2));
  // A renamed released migration and a database newer than the code are refused.
  StoreParams renamed = params;
  renamed.migrations[0].name = "something else";
  EXPECT_NE(ErrorOf([&] { Store::Open(dir.path(), renamed); }).find("must not change"),
            std::string::npos);
  StoreParams older = params;
  older.migrations.pop_back();
  const std::string e = ErrorOf([&] { Store::Open(dir.path(), older); });
  EXPECT_NE(e.find("grasp/2"), std::string::npos) << e;
  StoreParams unordered = params;
  std::swap(unordered.migrations[0], unordered.migrations[1]);
  EXPECT_NE(ErrorOf([&] { Store::Open(dir.path(), unordered); }).find("ascending"),
            std::string::npos);
}

TEST(Store, FailingMigrationRollsBack) {
  TempDir dir;
  StoreParams params;
  params.migrations = {{"demo", 1, "half broken",
                        "CREATE TABLE demo_a (id INTEGER); CREATE TABLE demo_a (id INTEGER);"}};
  const std::string e = ErrorOf([&] { Store::Open(dir.path(), params); });
  EXPECT_NE(e.find("demo/1 (half broken)"), std::string::npos) << e;
  EXPECT_NE(e.find("already exists"), std::string::npos) << e;  // sqlite3_errmsg
  params.migrations = {{"demo", 1, "half broken", "CREATE TABLE demo_a (id INTEGER);"}};
  auto store = Store::Open(dir.path(), params);  // demo_a was rolled back, so this works
  EXPECT_EQ(store->AppliedMigrations().size(), 3u);
}

// The operator page's activity log (issue 9): lines survive reopening, newest N oldest first.
TEST(Store, ActivityKeepsTheNewestLinesInOrder) {
  TempDir dir;
  {
    auto store = Store::Open(dir.path());
    std::vector<ActivityRecord> lines;
    lines.reserve(5);
    for (int i = 0; i < 5; ++i) {
      lines.push_back({0, i % 2 ? std::optional<std::string>("s1") : std::nullopt, 1000 + i,
                       i == 4 ? "bad" : "info", "line " + std::to_string(i)});
    }
    store->RecordActivity(lines);
  }
  auto store = Store::Open(dir.path());
  const auto last3 = store->ListActivity(3);
  ASSERT_EQ(last3.size(), 3u);
  EXPECT_EQ(last3[0].text, "line 2");
  EXPECT_EQ(last3[2].text, "line 4");
  EXPECT_EQ(last3[2].tone, "bad");
  EXPECT_EQ(last3[1].session_id, std::optional<std::string>("s1"));
  EXPECT_LT(last3[0].id, last3[1].id);
  EXPECT_EQ(store->ListActivity().size(), 5u);
}

TEST(Store, RecordAndList) {
  TempDir dir;
  auto store = Store::Open(dir.path());
  EXPECT_TRUE(store->RecordSession({"s1", 1000, "127.0.0.1:5000", "Chromium"}));
  store->RecordSession({"s2", 2000, "127.0.0.1:5001", "curl"});
  const auto sessions = store->ListSessions();
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].id, "s2");  // newest first
  EXPECT_EQ(sessions[1].user_agent, "Chromium");

  SnapshotRecord snap{"snap-1",
                      "s1",
                      1500,
                      "sim",
                      640,
                      480,
                      R"({"fx_px":525})",
                      R"({"xyz":[0,0,1]})",
                      Store::SnapshotFilesDir("snap-1")};
  store->RecordSnapshot(snap);
  const auto got = store->GetSnapshot("snap-1");
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->files_dir, "snapshots/snap-1");
  EXPECT_EQ(got->intrinsics_json, snap.intrinsics_json);
  EXPECT_EQ(*got->session_id, "s1");
  EXPECT_FALSE(store->GetSnapshot("nope").has_value());
  EXPECT_EQ(store->ListSnapshots("s1").size(), 1u);
  EXPECT_EQ(store->ListSnapshots("s2").size(), 0u);
  snap.id = "snap-2";
  snap.session_id = "unknown-session";
  const std::string fk = ErrorOf([&] { store->RecordSnapshot(snap); });
  EXPECT_NE(fk.find("FOREIGN KEY"), std::string::npos) << fk;
  EXPECT_NE(fk.find("INSERT INTO snapshots"), std::string::npos) << fk;  // the statement
  EXPECT_FALSE(store->RecordSession({"s1", 1, "", "other"}));  // idempotent: kept as it was
  EXPECT_EQ(store->ListSessions()[1].user_agent, "Chromium");

  for (int i = 0; i < 5; ++i) {
    store->RecordRequest(Request(i % 2 ? "s2" : "s1", i));
  }
  RequestRecord anonymous = Request("", 9);
  anonymous.session_id.reset();
  anonymous.status = 401;
  store->RecordRequest(anonymous);
  const auto s1 = store->ListRequests("s1");
  ASSERT_EQ(s1.size(), 3u);
  EXPECT_EQ(s1[1].query, "n=2");  // oldest first
  EXPECT_EQ(s1[1].response_body, R"({"id":"snap-2"})");
  EXPECT_DOUBLE_EQ(s1[1].duration_ms, 1.25);
  EXPECT_EQ(store->ListRequests("s1", 1, 1)[0].query, "n=2");  // limit, offset
  EXPECT_EQ(store->ListRequests("").size(), 6u);
  EXPECT_FALSE(store->ListRequests("")[5].session_id.has_value());
}

// Issue 11: the snapshot list reads one page (newest first) next to a cursor, not every row.
TEST(Store, SnapshotPagesNextToACursor) {
  TempDir dir;
  auto store = Store::Open(dir.path());
  store->RecordSession({"s1", 1, "", ""});
  for (int i = 0; i < 7; ++i) {
    const std::string id = "snap-" + std::to_string(i);
    store->RecordSnapshot({id, i % 2 ? std::optional<std::string>("s1") : std::nullopt, 100 + i,
                           "sim", 64, 48, "{}", "{}", Store::SnapshotFilesDir(id)});
  }
  auto ids = [](const std::optional<std::vector<SnapshotRecord>>& page) {
    std::vector<std::string> out;
    for (const auto& r : page.value()) out.push_back(r.id);
    return out;
  };
  using Ids = std::vector<std::string>;
  using Cursor = std::optional<std::string>;
  auto page = [&](int limit, Cursor before, Cursor after = std::nullopt,
                  const std::string& session = "") {
    SnapshotPageQuery q;
    q.session_id = session;
    q.limit = limit;
    q.before = std::move(before);
    q.after = std::move(after);
    return store->ListSnapshotPage(q);
  };
  EXPECT_EQ(ids(page(3, {})), (Ids{"snap-6", "snap-5", "snap-4"}));
  EXPECT_EQ(ids(page(3, "snap-4")), (Ids{"snap-3", "snap-2", "snap-1"}));
  EXPECT_EQ(ids(page(3, "snap-1")), (Ids{"snap-0"}));
  EXPECT_TRUE(page(3, "snap-0")->empty());
  EXPECT_EQ(ids(page(2, {}, "snap-1")), (Ids{"snap-3", "snap-2"}));  // right after it
  EXPECT_EQ(ids(page(9, "snap-5", "snap-2")), (Ids{"snap-4", "snap-3"}));
  EXPECT_EQ(ids(page(2, "snap-5", {}, "s1")), (Ids{"snap-3", "snap-1"}));
  EXPECT_FALSE(page(3, "snap-99").has_value());
  EXPECT_FALSE(page(3, {}, "snap-99").has_value());
  EXPECT_THROW(page(0, {}), std::invalid_argument);
  EXPECT_EQ(page(50, {})->front().time_unix_ms, 106);
  EXPECT_EQ(store->ListSnapshots("", 2, 0)[0].id, "snap-0");  // the old listing: oldest first
}

TEST(Store, BodiesTruncatedAndBinaryKeptAsSize) {
  TempDir dir;
  StoreParams params;
  params.max_body_bytes = 1000;
  auto store = Store::Open(dir.path(), params);
  RequestRecord big = Request("", 0);
  big.session_id.reset();
  big.request_body = std::string(5000, 'x');
  big.response_body = std::string(999, 'a') + "\xC3\xA9" + "tail";  // é across the cut
  const int64_t id = store->RecordRequest(big);
  RequestRecord jpeg = Request("", 1);
  jpeg.session_id.reset();
  jpeg.response_content_type = "image/jpeg";
  jpeg.response_body = std::string(40000, '\xFF');
  store->RecordRequest(jpeg);
  const auto rows = store->ListRequests("");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, id);
  EXPECT_EQ(rows[0].request_body.size(), 1000u);
  EXPECT_TRUE(rows[0].request_body_truncated);
  EXPECT_EQ(rows[0].response_body.size(), 999u);  // not split inside the UTF-8 sequence
  EXPECT_TRUE(rows[0].response_body_truncated);
  EXPECT_EQ(rows[0].response_size_bytes, 1005);
  EXPECT_TRUE(rows[1].response_body.empty());
  EXPECT_EQ(rows[1].response_size_bytes, 40000);
  EXPECT_EQ(rows[1].response_content_type, "image/jpeg");
}

TEST(Store, ConcurrentWritersFromFourThreads) {
  TempDir dir;
  auto store = Store::Open(dir.path());
  store->RecordSession({"s", 1, "", ""});
  constexpr int kThreads = 4, kEach = 250;
  std::vector<std::vector<int64_t>> ids(kThreads);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        ids[t].push_back(store->RecordRequest(Request("s", t * kEach + i)));
        if (i % 50 == 0) {
          store->ListRequests("s", 10, 0);  // readers interleave
        }
      }
    });
  }
  for (auto& th : threads) {
    th.join();
  }
  std::set<int64_t> all;
  for (const auto& v : ids) {
    all.insert(v.begin(), v.end());
  }
  EXPECT_EQ(all.size(), static_cast<size_t>(kThreads * kEach));
  EXPECT_EQ(store->CountRequests(), kThreads * kEach);
}

// The child records requests in a loop and reports each id over a pipe once RecordRequest
// has returned (= committed). The parent SIGKILLs it after a random number of reports, then
// reopens the database: every reported id must be there (at most one more, committed but not
// yet reported, may be too).
std::vector<int64_t> RunChildAndKill(const fs::path& data, int kill_after) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    try {
      auto store = Store::Open(data);
      for (int i = 0;; ++i) {
        const int64_t id = store->RecordRequest(Request("crash", i));
        if (::write(fds[1], &id, sizeof id) != sizeof id) {
          ::_exit(3);
        }
      }
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(fds[1]);
  std::vector<int64_t> reported;
  bool killed = false;
  for (;;) {
    pollfd pfd{fds[0], POLLIN, 0};
    if (::poll(&pfd, 1, 10000) <= 0) {
      break;  // bounded wait for the child's progress
    }
    int64_t id = 0;
    // Writes of <= PIPE_BUF bytes are atomic, so a report is never split.
    if (::read(fds[0], &id, sizeof id) != sizeof id) {
      break;  // EOF after the kill
    }
    reported.push_back(id);
    if (!killed && static_cast<int>(reported.size()) >= kill_after) {
      ::kill(pid, SIGKILL);
      killed = true;  // keep reading: reports already in the pipe were committed too
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(killed);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
  return reported;
}

TEST(Store, SigkillLosesNothingCommitted) {
  TempDir dir;
  Store::Open(dir.path())->RecordSession({"crash", 1, "", ""});  // closed before fork
  std::mt19937 rng(20240611);
  std::set<int64_t> reported_all;
  for (int round = 0; round < 3; ++round) {
    const int kill_after = std::uniform_int_distribution<int>(20, 400)(rng);
    const std::vector<int64_t> reported = RunChildAndKill(dir.path(), kill_after);
    ASSERT_GE(static_cast<int>(reported.size()), kill_after);
    reported_all.insert(reported.begin(), reported.end());
    auto store = Store::Open(dir.path());
    std::set<int64_t> present;
    for (const auto& r : store->ListRequests("crash", 1 << 20, 0)) {
      present.insert(r.id);
    }
    for (int64_t id : reported_all) {
      ASSERT_TRUE(present.count(id)) << "lost request " << id;
    }
    EXPECT_LE(present.size(), reported_all.size() + round + 1);
  }
}

TEST(Store, DefaultDataDirFollowsEnvironment) {
  const char* saved[3] = {std::getenv("TANDEM_DATA_DIR"), std::getenv("XDG_DATA_HOME"),
                          std::getenv("HOME")};
  const std::string keep[3] = {saved[0] ? saved[0] : "", saved[1] ? saved[1] : "",
                               saved[2] ? saved[2] : ""};
  ::setenv("TANDEM_DATA_DIR", "/tmp/td", 1);
  EXPECT_EQ(DefaultDataDir(), fs::path("/tmp/td"));
  ::unsetenv("TANDEM_DATA_DIR");
  ::setenv("XDG_DATA_HOME", "/tmp/xdg", 1);
  EXPECT_EQ(DefaultDataDir(), fs::path("/tmp/xdg/tandem"));
  ::unsetenv("XDG_DATA_HOME");
  ::setenv("HOME", "/home/op", 1);
  EXPECT_EQ(DefaultDataDir(), fs::path("/home/op/.local/share/tandem"));
  const char* names[3] = {"TANDEM_DATA_DIR", "XDG_DATA_HOME", "HOME"};
  for (int i = 0; i < 3; ++i) {
    if (saved[i]) {
      ::setenv(names[i], keep[i].c_str(), 1);
    } else {
      ::unsetenv(names[i]);
    }
  }
}

}  // namespace
}  // namespace tandem::store

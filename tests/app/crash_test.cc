// Durability: `tandem serve` is SIGKILLed while requests are in flight; after that, every
// request that a client got an answer for is in the store.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "../test_utilities/temp_dir.h"
#include "store/store.h"

namespace tandem {
namespace {

namespace fs = std::filesystem;

// The child `tandem serve` with its stdout on a pipe; its port parsed from the ready line.
struct ServeProcess {
  pid_t pid = -1;
  int port = 0;
  FILE* out_ = nullptr;

  void Start(const fs::path& data_dir) {
    int out[2];
    ASSERT_EQ(pipe(out), 0);
    pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      execl(TANDEM_BIN, TANDEM_BIN, "serve", "--port", "0", "--token", "crash-token", "--data-dir",
            data_dir.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    FILE* f = fdopen(out[0], "r");
    char line[512];
    // Blocks until the server prints its ready line (or exits: fgets returns null).
    while (fgets(line, sizeof line, f) != nullptr) {
      if (std::sscanf(line, "Tandem ready: http://127.0.0.1:%d/", &port) == 1) break;
    }
    out_ = f;  // kept open until the child is dead, so its later output never hits a closed pipe
    ASSERT_GT(port, 0) << "tandem serve did not print its ready line";
  }
  void Kill() {
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (out_ != nullptr) fclose(out_);
  }
};

TEST(Durability, EveryAnsweredRequestSurvivesSigkill) {
  const fs::path dir = tandem::testing::UniqueTempDir("crash_test");
  ServeProcess serve;
  ASSERT_NO_FATAL_FAILURE(serve.Start(dir));

  std::mutex mu;
  std::set<int> answered;
  std::atomic<int> next_probe{0};
  std::atomic<bool> stop{false};
  auto client_loop = [&](bool snapshots) {
    httplib::Client c("127.0.0.1", serve.port);
    c.set_default_headers({{"X-Tandem-Token", "crash-token"}});
    c.set_connection_timeout(2, 0);
    c.set_read_timeout(10, 0);
    for (int i = 0; i < 400 && !stop; ++i) {
      const int probe = next_probe++;
      const std::string path = "/api/v1/" + std::string(snapshots ? "snapshots" : "state") +
                               "?probe=" + std::to_string(probe);
      const auto r = snapshots ? c.Post(path, "{}", "application/json") : c.Get(path);
      if (!r) break;  // the server is gone
      if (r->status / 100 == 2) {
        std::lock_guard<std::mutex> lock(mu);
        answered.insert(probe);
      }
    }
  };
  std::vector<std::thread> clients;
  for (int t = 0; t < 4; ++t) clients.emplace_back(client_loop, t == 0);
  // Kill once a good number of answers are in, while the clients are still sending.
  for (int spins = 0; spins < 20000; ++spins) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (answered.size() >= 40) break;
    }
    std::this_thread::yield();
    usleep(500);  // bounded polling of the clients' progress, not a synchronisation sleep
  }
  serve.Kill();
  stop = true;
  for (auto& t : clients) t.join();
  ASSERT_GE(answered.size(), 40u);

  const auto db = store::Store::Open(dir);
  std::set<int> recorded;
  for (const auto& r : db->ListRequests("", 100000)) {
    int probe = -1;
    if (std::sscanf(r.query.c_str(), "probe=%d", &probe) == 1) recorded.insert(probe);
  }
  for (const int p : answered)
    EXPECT_TRUE(recorded.count(p)) << "answered request " << p << " lost";
  // Snapshots recorded before the kill have complete files.
  for (const auto& s : db->ListSnapshots("", 1000)) {
    EXPECT_TRUE(fs::exists(dir / s.files_dir / "snapshot.json")) << s.id;
  }
}

}  // namespace
}  // namespace tandem

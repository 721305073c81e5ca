#pragma once
// A workstation served over real HTTP on an ephemeral 127.0.0.1 port with a store in a fresh
// temp folder, as the API tests use it; with `robot` also the robot executor (physics as
// fast as it runs, jobs recorded in the folder's tandem.sqlite).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/activity_routes.h"
#include "app/api_routes.h"
#include "app/job_record.h"
#include "app/job_routes.h"
#include "app/live_camera_source.h"
#include "app/task_names.h"
#include "app/workstation.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "store/store.h"

// After the Eigen users: glibc's <resolv.h>, which httplib.h pulls in, defines `_res`.
#include <httplib.h>

namespace tandem::app {

struct ServedOptions {
  WorkstationParams workstation;
  bool robot = false;
  /** The executor's physics pace: 0 = as fast as it runs, 1 = real time. */
  double sim_speed = 0;
};

inline ServedOptions WithRobot() {
  ServedOptions o;
  o.robot = true;
  return o;
}

inline ServedOptions WithWorkstation(WorkstationParams p) {
  ServedOptions o;
  o.workstation = std::move(p);
  return o;
}

class ServedWorkstation {
 public:
  static constexpr const char* kToken = "test-token";

  explicit ServedWorkstation(const std::string& name, ServedOptions options = {}) {
    // pid-unique: tests of the same name in parallel ctest runs never share a folder.
    dir_ = std::filesystem::temp_directory_path() /
           ("tandem_served_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    db_ = store::Store::Open(dir_);
    options.workstation.store = db_.get();
    ws_ = std::make_unique<Workstation>(options.workstation);
    if (options.robot) {
      RobotExecutorParams ep;
      ep.sim_speed = options.sim_speed;
      recorder_ = std::make_shared<JobRecorder>(dir_);
      executor_ = std::make_unique<RobotExecutor>(
          ws_->scene(), ws_->robot(), ws_->joint_positions(), ep,
          MakeJobPublisher(events_, *ws_, recorder_), MakeWorldSync(*ws_));
      executor_->SetFrames(MakeFrames(*ws_));  // paper 002's fetch jobs, as `tandem serve`
    }
    server::ServerParams sp;
    sp.token = kToken;
    http_ = std::make_unique<server::HttpServer>(sp);
    live_ = std::make_unique<LiveCameraSource>(*ws_, LiveCameraParams{});
    services_ = RegisterApiRoutes(*http_, *ws_, events_, *live_, executor_.get());
    // As `tandem serve` wires it: the activity log and every request recorded.
    RegisterActivityRoutes(*http_, *db_);
    http_->SetCompletionHook(StoreHook(*db_));
    port_ = http_->Start();
  }
  ~ServedWorkstation() {
    events_.CloseAll();
    http_->Stop();
    if (services_.clearing) services_.clearing->Shutdown();
    executor_.reset();
    live_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ServedWorkstation(const ServedWorkstation&) = delete;
  ServedWorkstation& operator=(const ServedWorkstation&) = delete;

  httplib::Client Client(bool with_token = true) const {
    httplib::Client c("127.0.0.1", port_);
    if (with_token) c.set_default_headers({{"Authorization", std::string("Bearer ") + kToken}});
    c.set_read_timeout(60, 0);
    c.set_write_timeout(60, 0);
    return c;
  }
  const std::filesystem::path& dir() const { return dir_; }
  store::Store& db() { return *db_; }
  server::EventHub& events() { return events_; }
  RobotExecutor& executor() { return *executor_; }
  Workstation& workstation() { return *ws_; }
  const ApiServices& services() const { return services_; }
  server::HttpServer& http() { return *http_; }
  JobRecorder& recorder() { return *recorder_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<store::Store> db_;
  std::unique_ptr<Workstation> ws_;
  server::EventHub events_;
  std::shared_ptr<JobRecorder> recorder_;
  std::unique_ptr<RobotExecutor> executor_;
  std::unique_ptr<LiveCameraSource> live_;
  std::unique_ptr<server::HttpServer> http_;
  ApiServices services_;
  int port_ = 0;
};

/** The positions of /api/v1/state's joints, in its order. */
inline std::vector<double> JointPositions(httplib::Client& c) {
  std::vector<double> q;
  const auto r = c.Get("/api/v1/state");
  EXPECT_TRUE(r && r->status == 200);
  if (!r) return q;
  const nlohmann::json state = nlohmann::json::parse(r->body);
  for (const auto& j : state["robot"]["joints"]) q.push_back(j["position"].get<double>());
  return q;
}

/**
 * Polls GET /api/v1/jobs/{id} every 5 ms until the job runs at `stage` or ends (bounded at
 * 300 s, not timed); the last answer.
 */
inline nlohmann::json WaitRunningAt(httplib::Client& c, const std::string& id,
                                    const std::string& stage) {
  nlohmann::json j;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto r = c.Get("/api/v1/jobs/" + id);
    if (r && r->status == 200) {
      j = nlohmann::json::parse(r->body);
      const std::string state = j["state"];
      if ((state == "running" && j["stage"] == stage) || state == "done" || state == "failed" ||
          state == "cancelled") {
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return j;
}

/** How far /state's joints move over `ms` milliseconds, rad (the largest of any joint). */
inline double JointMotion(httplib::Client& c, int ms) {
  const std::vector<double> q0 = JointPositions(c);
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  const std::vector<double> q1 = JointPositions(c);
  double d = 0;
  for (size_t k = 0; k < std::min(q0.size(), q1.size()); ++k)
    d = std::max(d, std::abs(q1[k] - q0[k]));
  return d;
}

/**
 * After an e-stop: /state's joints stay within 1 mrad of where they are now for 30 control
 * ticks (1/60 s each, read every tick), the issue 10 criterion of a frozen arm.
 */
inline void ExpectFrozen(httplib::Client& c, const std::string& what,
                         const RobotExecutor* executor = nullptr) {
  // The stop lands within a tick; the first reading after it is the reference.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const uint64_t commands0 = executor ? executor->robot_commands() : 0;
  const std::vector<double> q0 = JointPositions(c);
  double worst = 0;
  for (int tick = 0; tick < 30; ++tick) {
    std::this_thread::sleep_for(std::chrono::microseconds(16667));
    const std::vector<double> q = JointPositions(c);
    ASSERT_EQ(q.size(), q0.size());
    for (size_t k = 0; k < q.size(); ++k) worst = std::max(worst, std::abs(q[k] - q0[k]));
  }
  std::printf("%s: joints moved at most %.2e rad over 30 ticks after the e-stop\n", what.c_str(),
              worst);
  EXPECT_LT(worst, 1e-3) << what << ": the arm still moves after the e-stop";
  if (executor) {
    // Nothing was commanded meanwhile: no target of the simulated robot changed.
    EXPECT_EQ(executor->robot_commands(), commands0)
        << what << ": commands reached the robot after the e-stop";
  }
}

}  // namespace tandem::app

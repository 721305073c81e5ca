#pragma once
// A workstation served over real HTTP on an ephemeral 127.0.0.1 port with a store in a fresh
// temp folder, as the API tests use it; with `robot` also the robot executor (physics as
// fast as it runs, jobs recorded in the folder's tandem.sqlite).

#include <filesystem>
#include <memory>
#include <string>

#include "app/api_routes.h"
#include "app/job_record.h"
#include "app/job_routes.h"
#include "app/live_camera_source.h"
#include "app/robot_executor.h"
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
    dir_ = std::filesystem::temp_directory_path() / ("tandem_served_" + name);
    std::filesystem::remove_all(dir_);
    db_ = store::Store::Open(dir_);
    options.workstation.store = db_.get();
    ws_ = std::make_unique<Workstation>(options.workstation);
    if (options.robot) {
      RobotExecutorParams ep;
      ep.sim_speed = 0;
      recorder_ = std::make_shared<JobRecorder>(dir_);
      executor_ = std::make_unique<RobotExecutor>(
          ws_->scene(), ws_->robot(), ws_->joint_positions(), ep,
          MakeJobPublisher(events_, *ws_, recorder_), MakeWorldSync(*ws_));
    }
    server::ServerParams sp;
    sp.token = kToken;
    http_ = std::make_unique<server::HttpServer>(sp);
    live_ = std::make_unique<LiveCameraSource>(*ws_, 20.0);
    services_ = RegisterApiRoutes(*http_, *ws_, events_, *live_, executor_.get());
    port_ = http_->Start();
  }
  ~ServedWorkstation() {
    events_.CloseAll();
    http_->Stop();
    if (services_.clearing) services_.clearing->Shutdown();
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

}  // namespace tandem::app

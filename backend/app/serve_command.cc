#include <csignal>
#include <iostream>
#include <thread>

#include "app/activity_routes.h"
#include "app/api_routes.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/job_routes.h"
#include "app/live_camera_source.h"
#include "app/selection_fitter.h"
#include "app/task_names.h"
#include "app/workstation.h"
#include "common/log.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "store/store.h"

namespace tandem::app {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;  // set by the signal handler only
void OnSignal(int sig) { g_stop_signal = sig; }

}  // namespace

int RunServe(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene")
      .Option("port")
      .Option("bind")
      .Flag("allow-remote")
      .Option("data-dir")
      .Option("replay")
      .Option("token")
      .Option("web-root")
      .Option("width")
      .Option("height")
      .Option("seed")
      .Option("egl-platform")
      .Option("sim-speed")
      .Flag("no-robot");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");

  const std::filesystem::path data_dir = args.GetOr("data-dir", store::DefaultDataDir().string());
  auto db = store::Store::Open(data_dir);

  WorkstationParams wp;
  wp.scene_path = args.GetOr("scene", "");
  if (auto r = args.Get("replay")) wp.replay_path = *r;
  wp.camera = sensor::RgbdCameraParams::WithSize(args.GetInt("width", 640, 64, 4096),
                                                 args.GetInt("height", 480, 48, 4096));
  wp.store = db.get();
  wp.seed = static_cast<uint64_t>(args.GetInt("seed", 1, 0, 1 << 30));
  wp.egl_platform = args.GetOr("egl-platform", "auto");
  Workstation workstation(wp);

  server::ServerParams sp;
  sp.bind_address = args.GetOr("bind", "127.0.0.1");
  sp.allow_remote = args.Has("allow-remote");
  sp.port = args.GetInt("port", 8080, 0, 65535);
  sp.token = args.GetOr("token", "");
  sp.web_root = args.GetOr("web-root", "");
  server::HttpServer http(sp);
  server::EventHub events;
  LiveCameraSource live(workstation, LiveCameraParams{});
  // The robot: its physics world and job queue (none when replaying recordings, or asked).
  std::unique_ptr<RobotExecutor> executor;
  if (!workstation.replaying() && !args.Has("no-robot")) {
    RobotExecutorParams ep;
    ep.sim_speed = args.GetDouble("sim-speed", 1.0, 0.0, 100.0);
    ep.runner.grasp_cache_dir = GraspCacheDir(workstation).string();
    executor = std::make_unique<RobotExecutor>(
        workstation.scene(), workstation.robot(), workstation.joint_positions(), ep,
        MakeJobPublisher(events, workstation, std::make_shared<JobRecorder>(db->data_dir())),
        MakeWorldSync(workstation));
    executor->SetLook(MakeLookHooks(workstation));
    executor->SetFrames(MakeFrames(workstation));  // paper 002's fetch jobs
  }
  const ApiServices services = RegisterApiRoutes(http, workstation, events, live, executor.get());
  RegisterActivityRoutes(http, *db);
  http.SetCompletionHook(StoreHook(*db));

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);  // a client that hangs up must not kill the server
  http.Start();
  std::cout << "data: " << db->data_dir().string() << std::endl;
  std::cout << "Tandem ready: " << http.PageUrl() << std::endl;
  while (g_stop_signal == 0) {
    // Signal-handler polling: handlers may not touch the server, so main wakes to check.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  TANDEM_LOG(kInfo, "stopping on signal " << g_stop_signal);
  events.CloseAll();
  http.Stop();
  if (services.clearing) services.clearing->Shutdown();
  executor.reset();  // cancels a running job: the arm stops within a tick
  return kExitOk;
}

}  // namespace tandem::app

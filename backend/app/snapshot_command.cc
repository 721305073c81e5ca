#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/workstation.h"
#include "sensor/recorded_source.h"
#include "sensor/snapshot_io.h"

namespace tandem::app {

int RunSnapshot(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("scene")
      .Option("out")
      .Flag("no-noise")
      .Option("width")
      .Option("height")
      .Flag("prosilica")
      .Option("replay")
      .Option("seed")
      .Option("egl-platform")
      .Option("pan")
      .Option("tilt");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  const auto out = args.Get("out");
  if (!out) throw UsageError("--out DIR is required");

  WorkstationParams wp;
  wp.scene_path = args.GetOr("scene", "");
  if (auto r = args.Get("replay")) wp.replay_path = *r;
  wp.camera = args.Has("prosilica")
                  ? sensor::RgbdCameraParams::Prosilica5Mp()
                  : sensor::RgbdCameraParams::WithSize(args.GetInt("width", 640, 64, 4096),
                                                       args.GetInt("height", 480, 48, 4096));
  wp.seed = static_cast<uint64_t>(args.GetInt("seed", 1, 0, 1 << 30));
  wp.egl_platform = args.GetOr("egl-platform", "auto");
  Workstation ws(wp);
  if (args.Has("pan") || args.Has("tilt")) {
    const HeadState h = ws.head();
    ws.SetHead(args.GetDouble("pan", h.pan_rad, -1e9, 1e9),
               args.GetDouble("tilt", h.tilt_rad, -1e9, 1e9));
  }

  SnapshotTiming timing;
  const auto snap = ws.TakeSnapshot(!args.Has("no-noise"), std::nullopt, &timing);
  sensor::WriteSnapshotFiles(*snap, *out);
  const nlohmann::json summary = {{"id", snap->id},
                                  {"out", *out},
                                  {"source", snap->source},
                                  {"width", snap->intrinsics.width},
                                  {"height", snap->intrinsics.height},
                                  {"valid_points", snap->cloud_C.CountValid()},
                                  {"timing_ms",
                                   {{"render", timing.capture.render_ms},
                                    {"readback", timing.capture.readback_ms},
                                    {"noise", timing.capture.noise_ms},
                                    {"cloud", timing.capture.cloud_ms},
                                    {"total", timing.capture.total_ms}}}};
  std::cout << summary.dump(2) << std::endl;
  return kExitOk;
}

}  // namespace tandem::app

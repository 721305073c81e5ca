// Workstation benchmark: snapshot cost (render + readback + noise + cloud) at 640x480 and
// 1280x960, 3D-view frames per second and the live stream's rate, each with the share spent
// in rendering, readback and encoding. Baselines measured in the same run: a bare
// render+readback of the same frame (the floor any snapshot pays), and PNG level 6 against
// JPEG for the live path. Prints; asserts nothing.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "app/live_camera_source.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "common/stopwatch.h"

namespace {

using Clock = std::chrono::steady_clock;
using tandem::app::Workstation;

struct Stats {
  double median = 0, p95 = 0;
};

Stats Summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 95 / 100)]};
}

double BareRenderMs(Workstation& ws, int w, int h, int iterations) {
  tandem::render::RenderRequest rr;
  rr.camera.intrinsics = tandem::CameraIntrinsics::FromHorizontalFov(w, h, 58.0 * M_PI / 180);
  rr.camera.X_WC = ws.CameraPose();
  const auto items = ws.CurrentDrawList();
  std::vector<double> times;
  tandem::render::RenderThread rt;  // its own context, as a bare renderer would have
  tandem::render::RenderOutput out;
  for (int i = 0; i < iterations; ++i) {
    const auto t0 = Clock::now();
    rt.Submit([&](tandem::render::Renderer& r) { r.Render(items, rr, out); }).get();
    times.push_back(tandem::MsSince(t0));
  }
  return Summarise(times).median;
}

void SnapshotRow(int w, int h, int iterations) {
  tandem::app::WorkstationParams p;
  p.camera = tandem::sensor::RgbdCameraParams::WithSize(w, h);
  Workstation ws(p);
  ws.TakeSnapshot(true, std::nullopt);  // warm-up: shader compile, mesh upload
  std::vector<double> total, render, readback, noise, cloud;
  for (int i = 0; i < iterations; ++i) {
    tandem::app::SnapshotTiming t;
    ws.TakeSnapshot(true, std::nullopt, &t);
    total.push_back(t.capture.total_ms);
    render.push_back(t.capture.render_ms);
    readback.push_back(t.capture.readback_ms);
    noise.push_back(t.capture.noise_ms);
    cloud.push_back(t.capture.cloud_ms);
  }
  const double bare = BareRenderMs(ws, w, h, iterations);
  const Stats s = Summarise(total);
  const double r = Summarise(render).median, rb = Summarise(readback).median;
  const double n = Summarise(noise).median, c = Summarise(cloud).median;
  std::printf(
      "snapshot %4dx%-4d  median %6.1f ms  p95 %6.1f ms | render %5.1f (%2.0f%%) readback %4.1f "
      "(%2.0f%%) "
      "noise %4.1f (%2.0f%%) cloud %4.1f (%2.0f%%) | baseline bare render+readback %5.1f ms, "
      "ratio %.2fx%s\n",
      w, h, s.median, s.p95, r, 100 * r / s.median, rb, 100 * rb / s.median, n, 100 * n / s.median,
      c, 100 * c / s.median, bare, s.median / bare,
      w == 640 ? (s.median < 30 ? "  [target < 30 ms: met]" : "  [target < 30 ms: MISSED]") : "");
}

void ViewRow(int iterations) {
  Workstation ws(tandem::app::WorkstationParams{});
  tandem::app::OrbitViewRequest v;
  ws.RenderViewJpeg(v);
  std::vector<double> total, render, readback, encode;
  const auto t0 = Clock::now();
  for (int i = 0; i < iterations; ++i) {
    v.azimuth_deg = 200 + 3 * i;  // an operator dragging: every frame a new view
    tandem::app::FrameTiming t;
    ws.RenderViewJpeg(v, &t);
    total.push_back(t.total_ms);
    render.push_back(t.render_ms);
    readback.push_back(t.readback_ms);
    encode.push_back(t.encode_ms);
  }
  const double fps = iterations / (tandem::MsSince(t0) / 1000);
  const Stats s = Summarise(total);
  const double r = Summarise(render).median, rb = Summarise(readback).median,
               e = Summarise(encode).median;
  std::printf(
      "3d view  640x480   %5.1f fps (median %5.1f ms, p95 %5.1f) | render %5.1f (%2.0f%%) readback "
      "%4.2f (%2.0f%%) "
      "jpeg %4.2f (%2.0f%%)  [target >= 20 fps: %s]\n",
      fps, s.median, s.p95, r, 100 * r / s.median, rb, 100 * rb / s.median, e, 100 * e / s.median,
      fps >= 20 ? "met" : "MISSED");
}

void LiveRow(double seconds) {
  Workstation ws(tandem::app::WorkstationParams{});
  tandem::app::LiveCameraSource live(
      ws, {.max_fps = 1000.0, .max_busy_fraction = 1.0});  // uncapped: what the stream can sustain
  std::string jpeg;
  int64_t seq = -1;
  live.NextJpeg(jpeg, seq, std::chrono::milliseconds(5000));
  int frames = 0;
  const auto t0 = Clock::now();
  while (tandem::MsSince(t0) < seconds * 1000) {
    if (live.NextJpeg(jpeg, seq, std::chrono::milliseconds(1000))) ++frames;
  }
  const double fps = frames / (tandem::MsSince(t0) / 1000);
  // Baseline for the encoder choice: the same frame as PNG level 6 and as JPEG.
  const auto snap = ws.TakeSnapshot(false, std::nullopt);
  auto t1 = Clock::now();
  const auto j = tandem::EncodeJpeg(snap->color, 75);
  const double jpeg_ms = tandem::MsSince(t1);
  t1 = Clock::now();
  const auto png = tandem::EncodePng(snap->color, 6);
  const double png_ms = tandem::MsSince(t1);
  std::printf(
      "live     640x480   %5.1f fps uncapped (served capped at 20) [target >= 15 fps: %s] | "
      "encode: jpeg %.2f ms (%zu KB) vs baseline png-6 %.1f ms (%zu KB): png/jpeg = %.0fx\n",
      fps, fps >= 15 ? "met" : "MISSED", jpeg_ms, j.size() / 1024, png_ms, png.size() / 1024,
      png_ms / jpeg_ms);
}

}  // namespace

int main(int argc, char** argv) {
  // The same allocator settings as the `tandem` executable (backend/app/main.cc).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  const int iterations = argc > 1 ? std::max(3, std::atoi(argv[1])) : 30;
  std::printf("workstation_bench: default scene, %d iterations per row\n", iterations);
  SnapshotRow(640, 480, iterations);
  SnapshotRow(1280, 960, std::max(3, iterations / 3));
  ViewRow(iterations * 2);
  LiveRow(3.0);
  return 0;
}

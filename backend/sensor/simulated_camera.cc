#include "sensor/simulated_camera.h"

#include <chrono>
#include <stdexcept>

#include "common/stopwatch.h"

namespace tandem::sensor {
namespace {}  // namespace

RgbdCameraParams RgbdCameraParams::Kinect() { return RgbdCameraParams{}; }

RgbdCameraParams RgbdCameraParams::Prosilica5Mp() {
  RgbdCameraParams p;
  p.intrinsics = CameraIntrinsics::FromHorizontalFov(2448, 2050, 45.0 * M_PI / 180);
  p.noise.image_focal_px = p.intrinsics.fx_px;
  return p;
}

RgbdCameraParams RgbdCameraParams::WithSize(int width, int height) {
  RgbdCameraParams p;
  p.intrinsics = CameraIntrinsics::FromHorizontalFov(width, height, 58.0 * M_PI / 180);
  return p;
}

SimulatedRgbdCamera::SimulatedRgbdCamera(render::RenderThread& render,
                                         const RgbdCameraParams& params)
    : render_(render), params_(params) {
  params_.intrinsics.Validate();
  params_.noise.Validate();
  if (!(params_.near_m > 0) || !(params_.far_m > params_.near_m)) {
    throw std::invalid_argument("camera near_m/far_m must satisfy 0 < near_m < far_m");
  }
}

Snapshot SimulatedRgbdCamera::Capture(const std::vector<render::DrawItem>& items,
                                      const Eigen::Isometry3d& X_WC,
                                      const std::vector<bool>& translucent_by_label,
                                      const std::vector<std::string>& label_names, bool noise,
                                      uint64_t seed, CaptureTiming* timing) const {
  const auto t0 = std::chrono::steady_clock::now();
  render::RenderRequest request;
  request.camera.intrinsics = params_.intrinsics;
  request.camera.X_WC = X_WC;
  request.camera.near_m = params_.near_m;
  request.camera.far_m = params_.far_m;

  // Render straight into the snapshot's own buffers: no copy of the images afterwards.
  Snapshot snap;
  render::RenderOutput out;
  render::RenderTiming render_timing = render_
                                           .Submit([&](render::Renderer& r) {
                                             r.Render(items, request, out);
                                             return r.last_timing();
                                           })
                                           .get();
  snap.color = std::move(out.color);
  snap.depth_m = std::move(out.depth_m);
  snap.labels = std::move(out.labels);

  const auto t_noise = std::chrono::steady_clock::now();
  if (noise && params_.noise.enabled) {
    DepthNoiseParams p = params_.noise;
    if (p.image_focal_px == 0) p.image_focal_px = params_.intrinsics.fx_px;
    ApplyDepthModel(p, *snap.labels, translucent_by_label, seed, snap.depth_m);
  }
  const double noise_ms = MsSince(t_noise);

  const auto t_cloud = std::chrono::steady_clock::now();
  BuildOrganizedCloud(snap.color, snap.depth_m, params_.intrinsics, snap.cloud_C);
  const double cloud_ms = MsSince(t_cloud);

  snap.source = "sim";
  snap.intrinsics = params_.intrinsics;
  snap.X_WC = X_WC;
  snap.label_names = label_names;
  snap.time_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  if (timing != nullptr) {
    timing->render_ms = render_timing.draw_ms;
    timing->readback_ms = render_timing.readback_ms;
    timing->noise_ms = noise_ms;
    timing->cloud_ms = cloud_ms;
    timing->total_ms = MsSince(t0);
  }
  return snap;
}

}  // namespace tandem::sensor

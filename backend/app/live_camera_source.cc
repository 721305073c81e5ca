#include "app/live_camera_source.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "common/log.h"

namespace tandem::app {

namespace {

const LiveCameraParams& Checked(const LiveCameraParams& p) {
  if (!(p.max_fps > 0.0)) throw std::invalid_argument("LiveCameraParams.max_fps must be > 0");
  if (!(p.max_busy_fraction > 0.0 && p.max_busy_fraction <= 1.0))
    throw std::invalid_argument("LiveCameraParams.max_busy_fraction must be in (0, 1]");
  return p;
}

}  // namespace

LiveCameraSource::LiveCameraSource(Workstation& workstation, const LiveCameraParams& params)
    : workstation_(workstation),
      period_(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / Checked(params).max_fps))),
      quality_(params.jpeg_quality),
      idle_per_busy_(1.0 / params.max_busy_fraction - 1.0) {}

bool LiveCameraSource::NextJpeg(std::string& bytes, int64_t& seq,
                                std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  if (seq_ > seq) {  // another viewer's frame this caller has not seen yet
    bytes = jpeg_;
    seq = seq_;
    return true;
  }
  // The next frame starts one period after the last one started, and no sooner than
  // idle_per_busy_ times its render time after it ended.
  const auto idle =
      std::chrono::duration_cast<std::chrono::nanoseconds>(last_render_ * idle_per_busy_);
  const auto wake = std::max(rendered_at_ - last_render_ + period_, rendered_at_ + idle);
  if (now < wake) {
    if (wake > deadline) return false;
    std::this_thread::sleep_until(wake);  // frame pacing, not synchronisation
  }
  const auto started = std::chrono::steady_clock::now();
  try {
    const std::vector<uint8_t> jpeg = workstation_.RenderLiveJpeg(quality_);
    jpeg_.assign(jpeg.begin(), jpeg.end());
  } catch (const std::exception& e) {
    TANDEM_LOG(kError, "live camera: " << e.what());
    return false;
  }
  rendered_at_ = std::chrono::steady_clock::now();
  last_render_ = rendered_at_ - started;
  bytes = jpeg_;
  seq = ++seq_;
  return true;
}

}  // namespace tandem::app

#include "app/live_camera_source.h"

#include <thread>

#include "common/log.h"

namespace tandem::app {

LiveCameraSource::LiveCameraSource(Workstation& workstation, double max_fps, int jpeg_quality)
    : workstation_(workstation),
      period_(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / max_fps))),
      quality_(jpeg_quality) {}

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
  if (now - rendered_at_ < period_) {
    const auto wake = rendered_at_ + period_;
    if (wake > deadline) return false;
    std::this_thread::sleep_until(wake);  // frame pacing, not synchronisation
  }
  try {
    const std::vector<uint8_t> jpeg = workstation_.RenderLiveJpeg(quality_);
    jpeg_.assign(jpeg.begin(), jpeg.end());
  } catch (const std::exception& e) {
    TANDEM_LOG(kError, "live camera: " << e.what());
    return false;
  }
  rendered_at_ = std::chrono::steady_clock::now();
  bytes = jpeg_;
  seq = ++seq_;
  return true;
}

}  // namespace tandem::app

#pragma once
/** @file The head camera as an MJPEG source: renders only while somebody watches. */

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "app/workstation.h"
#include "server/mjpeg_stream.h"

namespace tandem::app {

/** How fast the live camera may go. */
struct LiveCameraParams {
  double max_fps = 20.0;
  int jpeg_quality = 75;
  /**
   * The largest share of one core the stream may take: after a frame that took t to render,
   * the next starts no sooner than t * (1 / max_busy_fraction - 1) later. A GPU renders in a
   * few ms and keeps max_fps; CPU rendering (Mesa's llvmpipe, ~50 ms a frame on 2 cores) slows
   * to a few frames a second instead of taking a core from the operator's answers and the
   * browser. 1 disables the cap. In (0, 1].
   */
  double max_busy_fraction = 0.25;
};

/**
 * Renders a new head-camera JPEG when a viewer asks for a frame newer than the last one and
 * the last is older than the frame period (LiveCameraParams); several viewers share each
 * frame. Nothing is rendered while nobody watches. Thread-safe.
 */
class LiveCameraSource : public server::MjpegSource {
 public:
  /** Throws std::invalid_argument for max_fps <= 0 or max_busy_fraction outside (0, 1]. */
  LiveCameraSource(Workstation& workstation, const LiveCameraParams& params);
  bool NextJpeg(std::string& bytes, int64_t& seq, std::chrono::milliseconds timeout) override;

 private:
  Workstation& workstation_;
  const std::chrono::nanoseconds period_;
  const int quality_;
  const double idle_per_busy_;  // 1 / max_busy_fraction - 1
  std::chrono::nanoseconds last_render_{0};
  std::mutex mu_;  // held while rendering, so concurrent viewers wait for the same frame
  std::string jpeg_;
  int64_t seq_ = -1;
  std::chrono::steady_clock::time_point rendered_at_{};
};

}  // namespace tandem::app

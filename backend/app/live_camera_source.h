#pragma once
/** @file The head camera as an MJPEG source: renders only while somebody watches. */

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "app/workstation.h"
#include "server/mjpeg_stream.h"

namespace tandem::app {

/**
 * Renders a new head-camera JPEG when a viewer asks for a frame newer than the last one and
 * the last is older than the frame period; several viewers share each frame. Nothing is
 * rendered while nobody watches. Thread-safe.
 */
class LiveCameraSource : public server::MjpegSource {
 public:
  LiveCameraSource(Workstation& workstation, double max_fps, int jpeg_quality = 75);
  bool NextJpeg(std::string& bytes, int64_t& seq, std::chrono::milliseconds timeout) override;

 private:
  Workstation& workstation_;
  const std::chrono::nanoseconds period_;
  const int quality_;
  std::mutex mu_;  // held while rendering, so concurrent viewers wait for the same frame
  std::string jpeg_;
  int64_t seq_ = -1;
  std::chrono::steady_clock::time_point rendered_at_{};
};

}  // namespace tandem::app

#pragma once
/** @file MJPEG (multipart/x-mixed-replace) live streams of JPEG frames. */

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>

#include "server/http_types.h"

namespace tandem::server {

/** Where a live stream takes its frames from. Implementations must be thread-safe: every
 * open stream calls NextJpeg from its own connection thread. */
class MjpegSource {
 public:
  virtual ~MjpegSource() = default;
  /**
   * Waits up to `timeout` for a frame newer than `seq` (in: the last sequence number this
   * caller got, -1 for none). On success fills `bytes` (a complete JPEG) and `seq` and
   * returns true; returns false on timeout.
   */
  virtual bool NextJpeg(std::string& bytes, int64_t& seq, std::chrono::milliseconds timeout) = 0;
};

/** An MjpegSource that holds the latest frame a producer pushed. Thread-safe. */
class LatestJpegSource : public MjpegSource {
 public:
  /** Replaces the latest frame and wakes waiting streams; returns its sequence number. */
  int64_t Push(std::string jpeg);
  bool NextJpeg(std::string& bytes, int64_t& seq, std::chrono::milliseconds timeout) override;
  /** Sequence number of the latest frame, -1 before the first. */
  int64_t latest_seq() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::string jpeg_;
  int64_t seq_ = -1;
};

/** Parameters of the MJPEG handler. */
struct MjpegParams {
  /** Frames per second at most (a newer frame waits until its slot). */
  double max_fps = 15.0;
  /** The multipart boundary (without the leading "--"). */
  std::string boundary = "tandemframe";
};

/**
 * A handler streaming `source` as `multipart/x-mixed-replace; boundary=...`, each part with
 * Content-Type image/jpeg and Content-Length. Stops when the client disconnects or the server
 * stops. `source` must outlive the server. Throws std::invalid_argument for max_fps <= 0.
 */
Handler MjpegHandler(MjpegSource& source, MjpegParams params = {});

}  // namespace tandem::server

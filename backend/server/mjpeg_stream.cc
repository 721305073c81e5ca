#include "server/mjpeg_stream.h"

#include <memory>
#include <stdexcept>

namespace tandem::server {

int64_t LatestJpegSource::Push(std::string jpeg) {
  int64_t seq = 0;
  {
    std::lock_guard lock(mutex_);
    jpeg_ = std::move(jpeg);
    seq = ++seq_;
  }
  cv_.notify_all();
  return seq;
}

bool LatestJpegSource::NextJpeg(std::string& bytes, int64_t& seq,
                                std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!cv_.wait_for(lock, timeout, [&] { return seq_ > seq; })) return false;
  bytes = jpeg_;
  seq = seq_;
  return true;
}

int64_t LatestJpegSource::latest_seq() const {
  std::lock_guard lock(mutex_);
  return seq_;
}

namespace {

// One open MJPEG stream: waits for a newer frame, paces to max_fps, writes one part.
struct MjpegStream {
  MjpegSource* source = nullptr;
  MjpegParams params;
  int64_t seq = -1;
  std::string frame;
  std::chrono::steady_clock::time_point next_slot = std::chrono::steady_clock::now();

  bool Produce(StreamContext& context) {
    using namespace std::chrono;
    if (context.stopping()) return false;
    const auto now = steady_clock::now();
    if (now < next_slot) {
      return context.WaitFor(duration_cast<milliseconds>(next_slot - now) + milliseconds(1));
    }
    // Short slices, so a stopping server or a stalled source never holds the thread long.
    if (!source->NextJpeg(frame, seq, milliseconds(100))) return true;
    std::string part = "--" + params.boundary + "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                       std::to_string(frame.size()) + "\r\n\r\n";
    part += frame;
    part += "\r\n";
    next_slot = steady_clock::now() +
                duration_cast<steady_clock::duration>(duration<double>(1.0 / params.max_fps));
    return context.Write(part);
  }
};

}  // namespace

Handler MjpegHandler(MjpegSource& source, MjpegParams params) {
  if (!(params.max_fps > 0.0)) {
    throw std::invalid_argument("MjpegParams.max_fps must be > 0, got " +
                                std::to_string(params.max_fps));
  }
  if (params.boundary.empty()) throw std::invalid_argument("MjpegParams.boundary is empty");
  return [&source, params](const Request&) {
    auto stream = std::make_shared<MjpegStream>();
    stream->source = &source;
    stream->params = params;
    Response response;
    response.content_type = "multipart/x-mixed-replace; boundary=" + params.boundary;
    response.headers["Cache-Control"] = "no-cache, no-store";
    response.stream = [stream](StreamContext& context) { return stream->Produce(context); };
    return response;
  };
}

}  // namespace tandem::server

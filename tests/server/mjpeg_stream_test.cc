// MJPEG handler over a real connection: multipart framing, pacing source, stop.
#include "server/mjpeg_stream.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include "server/http_server.h"

namespace tandem::server {
namespace {

using std::chrono::milliseconds;

constexpr char kToken[] = "abcdabcdabcdabcdabcdabcdabcdabcd";

// A stand-in JPEG: SOI marker, a payload that names the frame, EOI marker.
std::string FakeJpeg(int i) {
  return "\xFF\xD8"
         "frame-" +
         std::to_string(i) + "\xFF\xD9";
}

TEST(LatestJpegSource, WaitsForANewerFrame) {
  LatestJpegSource source;
  std::string bytes;
  int64_t seq = -1;
  EXPECT_FALSE(source.NextJpeg(bytes, seq, milliseconds(0)));
  EXPECT_EQ(source.Push(FakeJpeg(0)), 0);
  ASSERT_TRUE(source.NextJpeg(bytes, seq, milliseconds(0)));
  EXPECT_EQ(seq, 0);
  EXPECT_EQ(bytes, FakeJpeg(0));
  EXPECT_FALSE(source.NextJpeg(bytes, seq, milliseconds(0)));  // nothing newer than 0
}

TEST(Mjpeg, RejectsNonPositiveFps) {
  LatestJpegSource source;
  EXPECT_THROW(MjpegHandler(source, {.max_fps = 0.0}), std::invalid_argument);
}

// Parses "--b\r\nContent-Type: image/jpeg\r\nContent-Length: N\r\n\r\n<N bytes>\r\n" parts.
std::vector<std::string> ParseParts(const std::string& stream, const std::string& boundary) {
  std::vector<std::string> parts;
  size_t pos = 0;
  while (true) {
    const std::string head = "--" + boundary + "\r\nContent-Type: image/jpeg\r\nContent-Length: ";
    if (stream.compare(pos, head.size(), head) != 0) break;
    pos += head.size();
    const size_t eol = stream.find("\r\n\r\n", pos);
    if (eol == std::string::npos) break;
    const size_t n = std::stoul(stream.substr(pos, eol - pos));
    pos = eol + 4;
    if (pos + n + 2 > stream.size()) break;
    parts.push_back(stream.substr(pos, n));
    EXPECT_EQ(stream.substr(pos + n, 2), "\r\n");
    pos += n + 2;
  }
  return parts;
}

TEST(Mjpeg, SendsFramesWithMultipartFraming) {
  LatestJpegSource source;
  ServerParams p;
  p.token = kToken;
  HttpServer server(p);
  server.Handle(Method::kGet, "/api/v1/live.mjpg",
                MjpegHandler(source, {.max_fps = 1000.0, .boundary = "bnd"}));
  const int port = server.Start();
  source.Push(FakeJpeg(0));

  std::string received;
  std::string content_type;
  httplib::Client cli("127.0.0.1", port);
  cli.set_read_timeout(10, 0);
  // The receiver pushes frame k once it has seen k frames, so every frame is delivered
  // (a newer push would otherwise replace one the stream had not sent yet).
  auto res = cli.Get(
      "/api/v1/live.mjpg", {{"X-Tandem-Token", kToken}},
      [&](const httplib::Response& r) {
        content_type = r.get_header_value("Content-Type");
        return true;
      },
      [&](const char* data, size_t n) {
        received.append(data, n);
        const int64_t frames = static_cast<int64_t>(ParseParts(received, "bnd").size());
        if (frames < 3 && source.latest_seq() < frames)
          source.Push(FakeJpeg(static_cast<int>(frames)));
        return frames < 3;
      });
  EXPECT_EQ(content_type, "multipart/x-mixed-replace; boundary=bnd");
  const auto parts = ParseParts(received, "bnd");
  ASSERT_GE(parts.size(), 3u);
  EXPECT_EQ(parts[0], FakeJpeg(0));
  EXPECT_EQ(parts[1], FakeJpeg(1));
  EXPECT_EQ(parts[2], FakeJpeg(2));
  server.Stop();
  EXPECT_EQ(server.active_streams(), 0);
}

}  // namespace
}  // namespace tandem::server

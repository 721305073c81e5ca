// Latency of a small keep-alive GET against HttpServer with TCP_NODELAY on and off, both
// measured in this run (a ratio against a baseline, not an absolute target). Why it matters:
// httplib writes headers and body separately, and Nagle holds the second write until the
// client's delayed ACK (~40 ms on Linux).
//
//   http_bench [requests=200]
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "server/http_server.h"

namespace {

using tandem::server::HttpServer;
using tandem::server::ServerParams;

struct Stats {
  double median_ms, p90_ms, mean_ms;
};

Stats Measure(bool nodelay, int requests) {
  ServerParams params;
  params.token = "bench";
  params.tcp_nodelay = nodelay;
  HttpServer server(params);
  httplib::Client client("127.0.0.1", server.Start());
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);  // isolate the server side
  const httplib::Headers auth = {{"X-Tandem-Token", "bench"}};
  std::vector<double> ms;
  for (int i = 0; i < requests + 10; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    auto res = client.Get("/api/v1/version", auth);
    const auto t1 = std::chrono::steady_clock::now();
    if (!res || res->status != 200) {
      std::fprintf(stderr, "request %d failed\n", i);
      std::exit(1);
    }
    if (i >= 10) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (double v : ms) sum += v;
  return {ms[ms.size() / 2], ms[ms.size() * 9 / 10], sum / ms.size()};
}

}  // namespace

int main(int argc, char** argv) {
  const int requests = argc > 1 ? std::max(10, std::atoi(argv[1])) : 200;
  const Stats on = Measure(true, requests);
  const Stats off = Measure(false, requests);
  std::printf("keep-alive GET /api/v1/version, %d requests each (after 10 warm-up)\n", requests);
  std::printf("%-16s %10s %10s %10s\n", "TCP_NODELAY", "median ms", "p90 ms", "mean ms");
  std::printf("%-16s %10.3f %10.3f %10.3f\n", "on (default)", on.median_ms, on.p90_ms, on.mean_ms);
  std::printf("%-16s %10.3f %10.3f %10.3f\n", "off (Nagle)", off.median_ms, off.p90_ms,
              off.mean_ms);
  std::printf("median ratio off/on: %.1fx\n", off.median_ms / on.median_ms);
  return 0;
}

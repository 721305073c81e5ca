#pragma once
/**
 * @file The embedded HTTP server: routes, token auth, JSON errors, static page, streams.
 * Domain-free: the app module registers the domain routes (state, snapshots, view, head).
 */

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "server/http_types.h"

namespace tandem::server {

/** Parameters of HttpServer. Defaults are safe for a single operator on this machine. */
struct ServerParams {
  /** Address to listen on. Anything but a loopback address needs `allow_remote`. */
  std::string bind_address = "127.0.0.1";
  /** TCP port; 0 picks a free one (HttpServer::port() reports it). */
  int port = 0;
  /** Must be true to bind a non-loopback address (CLI flag --allow-remote). */
  bool allow_remote = false;
  /** Access token for /api/; empty generates 128 random bits as 32 hex digits. */
  std::string token;
  /** Largest accepted request body in bytes; bigger ones get 413. Default 1 MiB. */
  size_t max_body_bytes = 1 << 20;
  /** Socket read and write timeouts. */
  std::chrono::milliseconds read_timeout{5000};
  std::chrono::milliseconds write_timeout{5000};
  /** Idle keep-alive connections are closed after this long (also bounds Stop()). */
  std::chrono::seconds keep_alive_timeout{2};
  /**
   * Requests one keep-alive connection may carry before the server closes it. httplib's
   * default of 5 made every fifth stroke of the page open a new connection (Chromium's socket
   * pool then adds its own wait); a page sends hundreds in a session.
   */
  int keep_alive_max_count = 1000;
  /**
   * Worker threads. Each open SSE or MJPEG stream holds one, so this must exceed
   * `max_streams` by the number of concurrent ordinary requests wanted.
   */
  int threads = 32;
  /** Concurrent streamed responses allowed; one more gets 503 "too_many_streams". */
  int max_streams = 16;
  /**
   * Folder to serve the page from (for editing web/ without a rebuild). Empty serves the
   * copies of web/ compiled into the binary.
   */
  std::filesystem::path web_root;
  /** Disable only to measure Nagle's cost (tests/bench/http_bench.cc). */
  bool tcp_nodelay = true;
};

/**
 * An HTTP/1.1 server on cpp-httplib with a thread pool.
 *
 * Routing: Handle() registers `pattern`s made of '/'-separated segments, where a segment
 * `{name}` matches any one non-empty segment (its value lands in Request::path_params).
 * An unknown /api/ path gets 404, a known path with another method 405 (with Allow), both as
 * JSON errors. Other GET paths serve the page's static files ("/" is index.html).
 *
 * Auth: every /api/ request must carry the token as `Authorization: Bearer <t>`,
 * `X-Tandem-Token: <t>`, cookie `tandem_token=<t>` or query `?token=<t>`; otherwise 401.
 * GET of a page file with a correct `?token=` sets the cookie (HttpOnly, SameSite=Strict),
 * and any page GET sets a `tandem_session` cookie if the client has none.
 *
 * Errors: a handler's HttpError becomes its status; std::invalid_argument 400 with its
 * message; any other exception 500. Every error body is {"error": {code, message, field}}.
 *
 * Record guarantee: the CompletionHook runs before the response is written, so when a
 * client has an answer, the hook has returned for it.
 *
 * Threading: handlers run concurrently on pool threads and must be thread-safe. Register
 * routes before Start(). Start/Stop from one thread.
 */
class HttpServer {
 public:
  /** Throws std::invalid_argument for a non-loopback address without allow_remote, or for
   * out-of-range params (port, threads, max_streams). */
  explicit HttpServer(ServerParams params = {});
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /** Registers a route. Throws std::logic_error after Start() or for a duplicate route. */
  void Handle(Method method, std::string pattern, Handler handler);
  /** The registered routes, in registration order: method and pattern ("/api/v1/jobs/{id}"). */
  std::vector<std::pair<Method, std::string>> Routes() const;
  /** Sets the hook called for every /api/ request (see RequestLog). Before Start(). */
  void SetCompletionHook(CompletionHook hook);
  /** Sets how exceptions that escape handlers become HTTP errors (ErrorMapper). Before Start(). */
  void SetErrorMapper(ErrorMapper mapper);

  /**
   * Binds and starts serving on a background thread; returns the bound port. Throws
   * std::runtime_error with the OS error text when it cannot bind.
   */
  int Start();
  /**
   * Stops accepting, ends open streams (their producers see stopping()) and joins all
   * threads. Idempotent; returns within about keep_alive_timeout even with open streams.
   */
  void Stop();

  /** The bound port (0 before Start()). */
  int port() const;
  /** The access token (generated one if params.token was empty). */
  const std::string& token() const;
  /** "http://<address>:<port>/?token=<token>", the URL to open the page with. */
  std::string PageUrl() const;
  /** Number of streamed responses open now. */
  int active_streams() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::server

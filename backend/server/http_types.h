#pragma once
/**
 * @file The server's plain request/response types. No httplib here: handlers see only these
 * values, so app code and tests never include the HTTP library.
 */

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tandem::server {

/** The HTTP methods a route can be registered for. */
enum class Method { kGet, kPost, kPut, kPatch, kDelete };

/** "GET", "POST", ... */
std::string_view MethodName(Method method);

/**
 * Thrown by a handler for a caller's mistake. The server turns it into a response with
 * `status` and the JSON body `{"error": {"code", "message", "field"}}` (field null if empty).
 */
class HttpError : public std::runtime_error {
 public:
  /** `status` must be 4xx or 5xx; `code` a snake_case word ("out_of_range"). */
  HttpError(int status, std::string code, const std::string& message,
            std::optional<std::string> field = std::nullopt);
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const std::optional<std::string>& field() const { return field_; }

 private:
  int status_;
  std::string code_;
  std::optional<std::string> field_;
};

/** One request as a handler sees it. Cheap to copy (the body is the largest part). */
struct Request {
  Method method = Method::kGet;
  /** Path without the query, e.g. "/api/v1/snapshots/12/color.jpg". */
  std::string path;
  /** Values of the pattern's `{name}` segments, e.g. {"id": "12"}. */
  std::map<std::string, std::string> path_params;
  /** Decoded query parameters (first value of each name). */
  std::map<std::string, std::string> query;
  /** Request headers with lower-case names. */
  std::map<std::string, std::string> headers;
  /** Value of Content-Type, empty if none. */
  std::string content_type;
  /** Raw body (at most ServerParams::max_body_bytes). */
  std::string body;
  /** Client session: cookie `tandem_session` or header `X-Tandem-Session`. */
  std::optional<std::string> session_id;

  /**
   * The body parsed as a JSON object; an empty body reads as `{}`. Throws HttpError 400
   * (code "malformed_json", field "body") naming the byte position of a parse error, or when
   * the body is not an object; HttpError 415 when a non-empty body is not application/json.
   */
  nlohmann::json JsonBody() const;
  /** Header value by (case-insensitive) name, or nullopt. */
  std::optional<std::string> Header(std::string_view name) const;
};

/**
 * What a long-lived (streamed) response writes to. Implemented by the server; one per
 * connection, used from that connection's thread only.
 */
class StreamContext {
 public:
  virtual ~StreamContext() = default;
  /** Sends bytes now. Returns false when the client has gone (stop producing). */
  virtual bool Write(std::string_view bytes) = 0;
  /** True once the server is stopping: finish promptly. */
  virtual bool stopping() const = 0;
  /** Waits up to `duration`, returning early (false) when the server stops; true otherwise. */
  virtual bool WaitFor(std::chrono::milliseconds duration) = 0;
};

/**
 * Produces a streamed body piece by piece. Called repeatedly on the connection's thread;
 * return true to be called again, false when the stream is complete. Each call should
 * return within ~100 ms when `stopping()` becomes true, so that Stop() never hangs.
 */
using StreamProducer = std::function<bool(StreamContext& context)>;

/** What a handler answers. */
struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  /** Extra response headers (name -> value). */
  std::map<std::string, std::string> headers;
  /** If set, the body is streamed (chunked) from this producer and `body` is ignored. */
  StreamProducer stream;

  /** 200 (or `status`) with `value` serialised as application/json. */
  static Response Json(const nlohmann::json& value, int status = 200);
  /** 200 with raw bytes of the given content type (image/jpeg, image/png, ...). */
  static Response Bytes(std::string content_type, std::string bytes);
};

/** A handler turns a request into a response, or throws (HttpError, std::invalid_argument). */
using Handler = std::function<Response(const Request&)>;

/**
 * What the completion hook sees for each /api/ request, just before the response is sent.
 * The `token` query parameter is redacted to "***".
 */
struct RequestLog {
  Method method = Method::kGet;
  std::string path;
  std::map<std::string, std::string> query;
  std::string request_body;
  int status = 0;
  std::string response_content_type;
  /** The response body when it is JSON; empty for images and streams. */
  std::string response_body;
  /** Wall time from the request's routing to the response being ready. */
  double duration_ms = 0.0;
  /** Unix time in milliseconds when the request was received. */
  int64_t time_unix_ms = 0;
  std::optional<std::string> session_id;
};

/**
 * Called once per /api/ request on the connection's thread, after the response is complete
 * and before any byte of it is written. If it throws, the client gets a 500 JSON error
 * (code "not_recorded") instead of the handler's answer. Must be thread-safe.
 */
using CompletionHook = std::function<void(const RequestLog&)>;

/**
 * Turns an exception a handler let escape into the HTTP error to answer with, or nullopt to
 * leave it to the server (std::invalid_argument 400, anything else 500). The app maps its
 * services' one error type here (app/service_http.h); the server knows no domain type.
 */
using ErrorMapper = std::function<std::optional<HttpError>(const std::exception&)>;

}  // namespace tandem::server

#include "server/http_server.h"

#include <httplib.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "server/internal_auth.h"
#include "server/internal_router.h"
#include "server/internal_static_files.h"
#include "server/json_error.h"

namespace tandem::server {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::string_view kApiPrefix = "/api/";
constexpr char kTokenCookie[] = "tandem_token";
constexpr char kSessionCookie[] = "tandem_session";

bool IsApiPath(std::string_view path) { return path.substr(0, kApiPrefix.size()) == kApiPrefix; }

int64_t UnixMs() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsJson(std::string_view content_type) {
  return content_type.substr(0, 16) == "application/json";
}

void ValidateParams(const ServerParams& p) {
  if (!p.allow_remote && !internal::IsLoopbackAddress(p.bind_address)) {
    throw std::invalid_argument("ServerParams.bind_address '" + p.bind_address +
                                "' is not a loopback address; set allow_remote (--allow-remote) "
                                "to listen on it");
  }
  if (p.port < 0 || p.port > 65535) {
    throw std::invalid_argument("ServerParams.port must be in [0, 65535], got " +
                                std::to_string(p.port));
  }
  if (p.keep_alive_max_count < 1) {
    throw std::invalid_argument("ServerParams.keep_alive_max_count must be >= 1, got " +
                                std::to_string(p.keep_alive_max_count));
  }
  if (p.max_streams < 1 || p.threads < p.max_streams + 2) {
    throw std::invalid_argument(
        "ServerParams.threads must be >= max_streams + 2 (streams each hold a thread), got "
        "threads=" +
        std::to_string(p.threads) + " max_streams=" + std::to_string(p.max_streams));
  }
}

Method MethodFromName(std::string_view name) {
  for (Method m : {Method::kGet, Method::kPost, Method::kPut, Method::kPatch, Method::kDelete}) {
    if (MethodName(m) == name) return m;
  }
  return Method::kGet;
}

std::string AllowHeader(const std::vector<Method>& methods) {
  std::string out;
  for (Method m : methods) {
    if (out.find(MethodName(m)) != std::string::npos) continue;
    if (!out.empty()) out += ", ";
    out += MethodName(m);
  }
  return out;
}

}  // namespace

class HttpServer::Impl {
 public:
  explicit Impl(ServerParams p)
      : params((ValidateParams(p), std::move(p))),
        token(params.token.empty() ? internal::RandomHex(16) : params.token),
        static_files(params.web_root) {}

  void Configure();
  void Dispatch(Method method, const httplib::Request& req, httplib::Response& res);
  Request ToRequest(Method method, const httplib::Request& req) const;
  Response ApiResponse(const Request& request);
  Response CallHandler(const Handler& handler, const Request& request);
  bool Authorized(const httplib::Request& req) const;
  void ServePage(const httplib::Request& req, httplib::Response& res);
  void RecordOrFail(const Request& request, Response& response, Clock::time_point start,
                    int64_t start_unix_ms);
  void WriteResponse(Response response, httplib::Response& res);
  httplib::Server::HandlerResponse OnHttpError(const httplib::Request& req, httplib::Response& res);

  ServerParams params;
  const std::string token;
  internal::Router router;
  CompletionHook hook;
  ErrorMapper map_error;
  internal::StaticFiles static_files;
  httplib::Server svr;
  std::thread thread;
  int port = 0;
  bool started = false;
  bool stopped = false;

  std::mutex stop_mutex;
  std::condition_variable stop_cv;
  std::atomic<bool> stopping{false};
  std::atomic<int> active_streams{0};
  std::atomic<bool> listen_returned{false};
};

// --- Streams -------------------------------------------------------------------------------

namespace {

/** StreamContext over one httplib DataSink; lives for one provider call. */
class SinkContext : public StreamContext {
 public:
  SinkContext(httplib::DataSink& sink, std::atomic<bool>& stopping, std::mutex& mutex,
              std::condition_variable& cv)
      : sink_(sink), stopping_(stopping), mutex_(mutex), cv_(cv) {}

  bool Write(std::string_view bytes) override {
    if (failed_ || !sink_.is_writable() || !sink_.write(bytes.data(), bytes.size())) {
      failed_ = true;
    }
    return !failed_;
  }
  bool stopping() const override { return stopping_.load(); }
  bool WaitFor(std::chrono::milliseconds duration) override {
    std::unique_lock lock(mutex_);
    return !cv_.wait_for(lock, duration, [&] { return stopping_.load(); });
  }
  bool failed() const { return failed_; }

 private:
  httplib::DataSink& sink_;
  std::atomic<bool>& stopping_;
  std::mutex& mutex_;
  std::condition_variable& cv_;
  bool failed_ = false;
};

}  // namespace

void HttpServer::Impl::WriteResponse(Response response, httplib::Response& res) {
  res.status = response.status;
  for (const auto& [name, value] : response.headers) res.set_header(name, value);
  if (!response.stream) {
    res.set_content(response.body, response.content_type);
    return;
  }
  StreamProducer producer = std::move(response.stream);
  res.set_chunked_content_provider(
      response.content_type,
      [this, producer](size_t, httplib::DataSink& sink) {
        SinkContext context(sink, stopping, stop_mutex, stop_cv);
        const bool more = !stopping.load() && producer(context);
        if (context.failed()) return false;  // client gone: abort the connection
        if (!more) sink.done();
        return true;
      },
      [this](bool) { active_streams.fetch_sub(1); });
}

// --- Requests ------------------------------------------------------------------------------

Request HttpServer::Impl::ToRequest(Method method, const httplib::Request& req) const {
  Request r;
  r.method = method;
  r.path = req.path;
  for (const auto& [name, value] : req.params) r.query.emplace(name, value);
  for (const auto& [name, value] : req.headers) r.headers.emplace(Lower(name), value);
  r.content_type = req.get_header_value("Content-Type");
  r.body = req.body;
  if (auto header = r.Header("x-tandem-session"); header && !header->empty()) {
    r.session_id = *header;
  } else {
    const auto cookies = internal::ParseCookies(req.get_header_value("Cookie"));
    if (auto it = cookies.find(kSessionCookie); it != cookies.end()) r.session_id = it->second;
  }
  return r;
}

bool HttpServer::Impl::Authorized(const httplib::Request& req) const {
  std::vector<std::string> presented;
  if (auto bearer = internal::BearerToken(req.get_header_value("Authorization"))) {
    presented.push_back(*bearer);
  }
  if (req.has_header("X-Tandem-Token")) presented.push_back(req.get_header_value("X-Tandem-Token"));
  const auto cookies = internal::ParseCookies(req.get_header_value("Cookie"));
  if (auto it = cookies.find(kTokenCookie); it != cookies.end()) presented.push_back(it->second);
  if (req.has_param("token")) presented.push_back(req.get_param_value("token"));
  bool ok = false;
  for (const std::string& t : presented) ok |= internal::ConstantTimeEquals(t, token);
  return ok;
}

Response HttpServer::Impl::CallHandler(const Handler& handler, const Request& request) {
  try {
    Response response = handler(request);
    if (response.status >= 400 && response.body.empty() && !response.stream) {
      return ErrorResponse(response.status, "error", "request failed");
    }
    return response;
  } catch (const HttpError& e) {
    return ErrorResponse(e.status(), e.code(), e.what(), e.field());
  } catch (const std::exception& e) {
    if (map_error) {
      if (const std::optional<HttpError> mapped = map_error(e)) {
        return ErrorResponse(mapped->status(), mapped->code(), mapped->what(), mapped->field());
      }
    }
    if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) {
      return ErrorResponse(400, "invalid_argument", e.what());
    }
    return ErrorResponse(500, "internal", std::string("internal error: ") + e.what());
  } catch (...) {
    return ErrorResponse(500, "internal", "internal error (unknown exception)");
  }
}

Response HttpServer::Impl::ApiResponse(const Request& request) {
  internal::Router::Result found = router.Find(request.method, request.path);
  if (found.outcome == internal::Router::Outcome::kNotFound) {
    return ErrorResponse(404, "not_found", "no API route " + request.path);
  }
  if (found.outcome == internal::Router::Outcome::kWrongMethod) {
    Response r = ErrorResponse(405, "method_not_allowed",
                               std::string(MethodName(request.method)) + " is not allowed on " +
                                   request.path + "; allowed: " + AllowHeader(found.allowed));
    r.headers["Allow"] = AllowHeader(found.allowed);
    return r;
  }
  Request routed = request;
  routed.path_params = std::move(found.path_params);
  Response response = CallHandler(*found.handler, routed);
  if (response.stream) {
    // Each stream holds a pool thread for its lifetime; refuse beyond the cap so that
    // ordinary requests always find a free thread.
    if (active_streams.fetch_add(1) >= params.max_streams) {
      active_streams.fetch_sub(1);
      return ErrorResponse(503, "too_many_streams",
                           "at most " + std::to_string(params.max_streams) +
                               " streams may be open at once; close one and retry");
    }
  }
  return response;
}

void HttpServer::Impl::RecordOrFail(const Request& request, Response& response,
                                    Clock::time_point start, int64_t start_unix_ms) {
  if (!hook) return;
  RequestLog log;
  log.method = request.method;
  log.path = request.path;
  log.query = request.query;
  if (auto it = log.query.find("token"); it != log.query.end()) it->second = "***";
  log.request_body = request.body;
  log.status = response.status;
  log.response_content_type = response.content_type;
  if (IsJson(response.content_type) && !response.stream) log.response_body = response.body;
  log.duration_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  log.time_unix_ms = start_unix_ms;
  log.session_id = request.session_id;
  try {
    hook(log);
  } catch (const std::exception& e) {
    // The answer must not leave unrecorded: replace it with an error the client can see.
    if (response.stream) active_streams.fetch_sub(1);
    response = ErrorResponse(500, "not_recorded",
                             std::string("the request could not be recorded: ") + e.what());
  }
}

void HttpServer::Impl::Dispatch(Method method, const httplib::Request& req,
                                httplib::Response& res) {
  const auto start = Clock::now();
  const int64_t start_unix_ms = UnixMs();
  if (!IsApiPath(req.path)) {
    ServePage(req, res);
    return;
  }
  Request request = ToRequest(method, req);
  Response response = Authorized(req)
                          ? ApiResponse(request)
                          : ErrorResponse(401, "unauthorized",
                                          "missing or wrong access token; open the URL that "
                                          "'tandem serve' printed");
  response.headers["Cache-Control"] = "no-store";
  RecordOrFail(request, response, start, start_unix_ms);
  WriteResponse(std::move(response), res);
}

void HttpServer::Impl::ServePage(const httplib::Request& req, httplib::Response& res) {
  std::optional<internal::StaticFile> file;
  if (req.method == "GET" || req.method == "HEAD") file = static_files.Find(req.path);
  if (!file) {
    WriteResponse(ErrorResponse(404, "not_found", "no page file " + req.path), res);
    return;
  }
  res.status = 200;
  res.set_content(file->body, file->content_type);
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; "
                 "script-src 'self'; connect-src 'self'; frame-ancestors 'none'");
  const auto cookies = internal::ParseCookies(req.get_header_value("Cookie"));
  if (req.has_param("token") && internal::ConstantTimeEquals(req.get_param_value("token"), token)) {
    res.headers.emplace("Set-Cookie", std::string(kTokenCookie) + "=" + token +
                                          "; Path=/; HttpOnly; SameSite=Strict");
  }
  if (!cookies.contains(kSessionCookie)) {
    res.headers.emplace("Set-Cookie", std::string(kSessionCookie) + "=" + internal::RandomHex(8) +
                                          "; Path=/; HttpOnly; SameSite=Strict");
  }
}

httplib::Server::HandlerResponse HttpServer::Impl::OnHttpError(const httplib::Request& req,
                                                               httplib::Response& res) {
  // Our own error responses already carry a JSON body; this fills those httplib made itself
  // (body over the limit, unparsable request) and records them like any other.
  if (!res.body.empty() || res.content_provider_)
    return httplib::Server::HandlerResponse::Unhandled;
  Response response;
  if (res.status == 413) {
    response = ErrorResponse(
        413, "payload_too_large",
        "request body exceeds the limit of " + std::to_string(params.max_body_bytes) + " bytes",
        "body");
  } else if (res.status == 400 &&
             (req.method == "POST" || req.method == "PUT" || req.method == "PATCH") &&
             !req.has_header("Content-Length") && !req.has_header("Transfer-Encoding")) {
    // httplib cannot tell where a body without a length ends; say what to send instead.
    res.status = 411;
    response = ErrorResponse(411, "length_required",
                             "a " + req.method +
                                 " needs a Content-Length header (an empty body is fine: "
                                 "curl -d '' or -d '{}')",
                             "Content-Length");
  } else {
    response = ErrorResponse(
        res.status, "bad_request",
        "the HTTP request could not be processed (status " + std::to_string(res.status) + ")");
  }
  if (IsApiPath(req.path)) {
    Request request = ToRequest(MethodFromName(req.method), req);
    RecordOrFail(request, response, Clock::now(), UnixMs());
  }
  res.status = response.status;
  res.set_content(response.body, response.content_type);
  return httplib::Server::HandlerResponse::Handled;
}

void HttpServer::Impl::Configure() {
  const int threads = params.threads;
  svr.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  svr.set_tcp_nodelay(params.tcp_nodelay);
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind a port that is
  // in use; keep only SO_REUSEADDR so a busy port fails loudly in Start().
  svr.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  svr.set_payload_max_length(params.max_body_bytes);
  const auto sec = [](std::chrono::milliseconds d) {
    return static_cast<time_t>(d.count() / 1000);
  };
  const auto usec = [](std::chrono::milliseconds d) {
    return static_cast<time_t>((d.count() % 1000) * 1000);
  };
  svr.set_read_timeout(sec(params.read_timeout), usec(params.read_timeout));
  svr.set_write_timeout(sec(params.write_timeout), usec(params.write_timeout));
  svr.set_keep_alive_timeout(static_cast<time_t>(params.keep_alive_timeout.count()));
  svr.set_keep_alive_max_count(static_cast<size_t>(params.keep_alive_max_count));
  // One catch-all per method: routing, 404 and 405 are ours, so every answer has our shape.
  const auto route = [this](Method method) {
    return [this, method](const httplib::Request& req, httplib::Response& res) {
      Dispatch(method, req, res);
    };
  };
  svr.Get(".*", route(Method::kGet));
  svr.Post(".*", route(Method::kPost));
  svr.Put(".*", route(Method::kPut));
  svr.Patch(".*", route(Method::kPatch));
  svr.Delete(".*", route(Method::kDelete));
  svr.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request& req, httplib::Response& res) {
        return OnHttpError(req, res);
      }));
  svr.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        // Dispatch catches everything; this is a backstop for failures inside httplib callbacks.
        res.status = 500;
        res.set_content(ErrorJson("internal", "internal server error").dump(), "application/json");
      });
}

// --- HttpServer ----------------------------------------------------------------------------

HttpServer::HttpServer(ServerParams params) : impl_(std::make_unique<Impl>(std::move(params))) {
  impl_->Configure();
  Handle(Method::kGet, "/api/v1/version", [](const Request&) {
    return Response::Json({{"api", "v1"}, {"server", "tandem 0.1"}});
  });
}

HttpServer::~HttpServer() { Stop(); }

std::vector<std::pair<Method, std::string>> HttpServer::Routes() const {
  return impl_->router.List();
}

void HttpServer::Handle(Method method, std::string pattern, Handler handler) {
  if (impl_->started) throw std::logic_error("HttpServer::Handle(" + pattern + ") after Start()");
  impl_->router.Add(method, pattern, std::move(handler));
}

void HttpServer::SetErrorMapper(ErrorMapper mapper) {
  if (impl_->started) throw std::logic_error("HttpServer::SetErrorMapper after Start()");
  impl_->map_error = std::move(mapper);
}

void HttpServer::SetCompletionHook(CompletionHook hook) {
  if (impl_->started) throw std::logic_error("HttpServer::SetCompletionHook after Start()");
  impl_->hook = std::move(hook);
}

int HttpServer::Start() {
  Impl& s = *impl_;
  if (s.started) throw std::logic_error("HttpServer::Start() called twice");
  errno = 0;
  int bound = -1;
  if (s.params.port == 0) {
    bound = s.svr.bind_to_any_port(s.params.bind_address);
  } else if (s.svr.bind_to_port(s.params.bind_address, s.params.port)) {
    bound = s.params.port;
  }
  if (bound <= 0) {
    const int err = errno;
    throw std::runtime_error("cannot listen on " + s.params.bind_address + ":" +
                             std::to_string(s.params.port) + ": " +
                             (err ? std::strerror(err) : "bind failed"));
  }
  s.port = bound;
  s.started = true;
  s.thread = std::thread([&s] {
    s.svr.listen_after_bind();
    s.listen_returned = true;
  });
  // httplib's stop() is a no-op until its accept loop has started, so a Stop() right after
  // Start() would leave the loop running and join() hanging: wait for the loop here.
  while (!s.svr.is_running() && !s.listen_returned) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return bound;
}

void HttpServer::Stop() {
  Impl& s = *impl_;
  if (!s.started || s.stopped) return;
  s.stopped = true;
  {
    std::lock_guard lock(s.stop_mutex);
    s.stopping = true;
  }
  s.stop_cv.notify_all();
  s.svr.stop();
  if (s.thread.joinable()) s.thread.join();
}

int HttpServer::port() const { return impl_->port; }
const std::string& HttpServer::token() const { return impl_->token; }
int HttpServer::active_streams() const { return impl_->active_streams.load(); }

std::string HttpServer::PageUrl() const {
  const std::string& host = impl_->params.bind_address;
  const std::string shown = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  return "http://" + shown + ":" + std::to_string(impl_->port) + "/?token=" + impl_->token;
}

}  // namespace tandem::server

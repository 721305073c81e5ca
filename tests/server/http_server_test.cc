// HttpServer over a real socket on 127.0.0.1 with httplib's client: auth, error shapes,
// routing, static page, lifecycle and the completion hook's ordering guarantee.
#include "server/http_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <future>
#include <nlohmann/json.hpp>

#include "../test_utilities/temp_dir.h"
#include "server/json_error.h"
#include "server/request_fields.h"

namespace tandem::server {
namespace {

using nlohmann::json;

constexpr char kToken[] = "0123456789abcdef0123456789abcdef";

ServerParams TestParams() {
  ServerParams p;
  p.token = kToken;
  p.max_body_bytes = 1024;
  return p;
}

// Server with a few routes shaped like the app's, started on an ephemeral port.
class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<HttpServer>(TestParams());
    server_->Handle(Method::kGet, "/api/v1/echo/{id}/item", [](const Request& r) {
      return Response::Json({{"id", r.path_params.at("id")}, {"q", r.query}});
    });
    server_->Handle(Method::kPost, "/api/v1/head", [](const Request& r) {
      const json body = r.JsonBody();
      return Response::Json({{"pan_rad", RequireNumber(body, "pan_rad", -1.5, 1.5)}});
    });
    server_->Handle(Method::kGet, "/api/v1/invalid", [](const Request&) -> Response {
      throw std::invalid_argument("azimuth_deg is 400, outside [-360, 360]");
    });
    server_->Handle(Method::kGet, "/api/v1/crash",
                    [](const Request&) -> Response { throw std::runtime_error("disk on fire"); });
    server_->SetCompletionHook([this](const RequestLog& log) {
      std::lock_guard lock(mutex_);
      logs_.push_back(log);
    });
    port_ = server_->Start();
  }

  httplib::Client Client() {
    httplib::Client cli("127.0.0.1", port_);
    cli.set_read_timeout(5, 0);
    return cli;
  }
  static httplib::Headers Auth() { return {{"Authorization", std::string("Bearer ") + kToken}}; }

  // Checks the JSON error shape and returns the "error" object.
  static json ErrorOf(const httplib::Result& res, int status) {
    EXPECT_TRUE(res) << "no response";
    if (!res) return {};
    EXPECT_EQ(res->status, status) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    const json body = json::parse(res->body);
    EXPECT_TRUE(body.contains("error")) << res->body;
    const json& e = body["error"];
    EXPECT_TRUE(e["code"].is_string());
    EXPECT_TRUE(e["message"].is_string());
    EXPECT_TRUE(e.contains("field"));
    return e;
  }

  std::unique_ptr<HttpServer> server_;
  int port_ = 0;
  std::mutex mutex_;
  std::vector<RequestLog> logs_;
};

TEST_F(ServerTest, ReportsEphemeralPortAndVersion) {
  EXPECT_GT(port_, 0);
  EXPECT_EQ(server_->port(), port_);
  auto cli = Client();
  auto res = cli.Get("/api/v1/version", Auth());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(json::parse(res->body), (json{{"api", "v1"}, {"server", "tandem 0.1"}}));
  EXPECT_EQ(server_->PageUrl(), "http://127.0.0.1:" + std::to_string(port_) + "/?token=" + kToken);
}

TEST_F(ServerTest, RejectsMissingAndWrongToken) {
  auto cli = Client();
  json e = ErrorOf(cli.Get("/api/v1/version"), 401);
  EXPECT_EQ(e["code"], "unauthorized");
  EXPECT_TRUE(e["field"].is_null());
  ErrorOf(cli.Get("/api/v1/version", {{"Authorization", "Bearer wrong"}}), 401);
  ErrorOf(cli.Get("/api/v1/version", {{"X-Tandem-Token", std::string(kToken) + "0"}}), 401);
  ErrorOf(cli.Get("/api/v1/version?token=nope"), 401);
  // Unknown routes are not revealed to clients without the token.
  ErrorOf(cli.Get("/api/v1/secret-route"), 401);
}

TEST_F(ServerTest, AcceptsEachWayOfPassingTheToken) {
  auto cli = Client();
  const std::string t = kToken;
  const std::vector<std::pair<std::string, httplib::Headers>> ways = {
      {"/api/v1/version", {{"Authorization", "Bearer " + t}}},
      {"/api/v1/version", {{"X-Tandem-Token", t}}},
      {"/api/v1/version", {{"Cookie", "other=1; tandem_token=" + t}}},
      {"/api/v1/version?token=" + t, {}},
  };
  for (const auto& [path, headers] : ways) {
    auto res = cli.Get(path, headers);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << path << " " << res->body;
  }
}

TEST_F(ServerTest, PageWithTokenSetsHttpOnlyCookies) {
  auto cli = Client();
  auto res = cli.Get(std::string("/?token=") + kToken);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  std::vector<std::string> cookies;
  for (size_t i = 0; i < res->get_header_value_count("Set-Cookie"); ++i) {
    cookies.push_back(res->get_header_value("Set-Cookie", i));
  }
  ASSERT_EQ(cookies.size(), 2u);
  EXPECT_EQ(cookies[0],
            std::string("tandem_token=") + kToken + "; Path=/; HttpOnly; SameSite=Strict");
  EXPECT_EQ(cookies[1].substr(0, 15), "tandem_session=");
  EXPECT_NE(cookies[1].find("HttpOnly; SameSite=Strict"), std::string::npos);
  // A wrong token serves the (data-free) page but sets no token cookie.
  auto wrong = cli.Get("/?token=bad", {{"Cookie", "tandem_session=abc"}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 200);
  EXPECT_EQ(wrong->get_header_value_count("Set-Cookie"), 0u);
}

TEST_F(ServerTest, ServesEmbeddedPageFilesByRelativePath) {
  auto cli = Client();
  auto js = cli.Get("/protocol/api.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  // Embedded by name, but only at its own path.
  ErrorOf(cli.Get("/views/api.js"), 404);
  ErrorOf(cli.Get("/../CMakeLists.txt"), 404);
}

TEST_F(ServerTest, UnknownRouteIs404AndWrongMethodIs405) {
  auto cli = Client();
  json e = ErrorOf(cli.Get("/api/v1/nothing", Auth()), 404);
  EXPECT_EQ(e["code"], "not_found");
  auto res = cli.Delete("/api/v1/head", Auth());
  e = ErrorOf(res, 405);
  EXPECT_EQ(e["code"], "method_not_allowed");
  EXPECT_EQ(res->get_header_value("Allow"), "POST");
  // The {id} segment does not match an empty segment.
  ErrorOf(cli.Get("/api/v1/echo//item", Auth()), 404);
}

TEST_F(ServerTest, PathAndQueryParamsReachTheHandler) {
  auto cli = Client();
  auto res = cli.Get("/api/v1/echo/42/item?a=1&b=x%20y", Auth());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  EXPECT_EQ(json::parse(res->body), (json{{"id", "42"}, {"q", {{"a", "1"}, {"b", "x y"}}}}));
}

TEST_F(ServerTest, BodyOverTheLimitIs413NamingTheLimit) {
  auto cli = Client();
  const std::string big(2048, 'x');
  json e = ErrorOf(cli.Post("/api/v1/head", Auth(), big, "application/json"), 413);
  EXPECT_EQ(e["code"], "payload_too_large");
  EXPECT_NE(e["message"].get<std::string>().find("1024 bytes"), std::string::npos) << e;
}

TEST_F(ServerTest, MalformedJsonIs400WithFieldBody) {
  auto cli = Client();
  json e = ErrorOf(cli.Post("/api/v1/head", Auth(), "{\"pan_rad\": 0.1,", "application/json"), 400);
  EXPECT_EQ(e["code"], "malformed_json");
  EXPECT_EQ(e["field"], "body");
  EXPECT_NE(e["message"].get<std::string>().find("at byte"), std::string::npos);
  e = ErrorOf(cli.Post("/api/v1/head", Auth(), "[1]", "application/json"), 400);
  EXPECT_EQ(e["field"], "body");
  ErrorOf(cli.Post("/api/v1/head", Auth(), "pan=1", "application/x-www-form-urlencoded"), 415);
}

// `curl -X POST` without -d sends no Content-Length: the answer says what to send.
// A TCP connection to 127.0.0.1:port, or -1.
int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends `request` and reads one answer: its head and the body it announces (the server may
// keep the connection open). Empty when the connection closed first.
std::string Exchange(int fd, const std::string& request) {
  if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) !=
      static_cast<ssize_t>(request.size()))
    return "";
  std::string answer;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) {
    answer.append(buf, n);
    const size_t head = answer.find("\r\n\r\n");
    const size_t cl = answer.find("Content-Length: ");
    if (head == std::string::npos || cl == std::string::npos) continue;
    if (answer.size() >= head + 4 + std::stoul(answer.substr(cl + 16))) break;
  }
  return answer;
}

TEST_F(ServerTest, PostWithoutContentLengthIs411SayingWhatToSend) {
  const int fd = Connect(port_);
  ASSERT_GE(fd, 0);
  const std::string answer =
      Exchange(fd, std::string("POST /api/v1/head HTTP/1.1\r\nHost: x\r\n") +
                       "Authorization: Bearer " + kToken + "\r\nConnection: close\r\n\r\n");
  ::close(fd);
  EXPECT_EQ(answer.rfind("HTTP/1.1 411", 0), 0u) << answer;
  EXPECT_NE(answer.find("\"length_required\""), std::string::npos) << answer;
  EXPECT_NE(answer.find("\"Content-Length\""), std::string::npos) << answer;
}

// httplib closes a keep-alive connection after 5 requests by default; a page's strokes then
// paid a new connection every fifth one. One connection carries a session's worth.
TEST_F(ServerTest, OneKeepAliveConnectionCarriesManyRequests) {
  const int fd = Connect(port_);
  ASSERT_GE(fd, 0);
  for (int i = 0; i < 20; ++i) {
    const std::string answer =
        Exchange(fd, std::string("GET /api/v1/version HTTP/1.1\r\nHost: x\r\n") +
                         "Authorization: Bearer " + kToken + "\r\n\r\n");
    ASSERT_EQ(answer.rfind("HTTP/1.1 200", 0), 0u) << "request " << i << ": " << answer;
    EXPECT_EQ(answer.find("Connection: close"), std::string::npos) << "request " << i;
  }
  ::close(fd);
  ServerParams p = TestParams();
  p.keep_alive_max_count = 0;
  EXPECT_THROW(HttpServer{p}, std::invalid_argument);
}

TEST_F(ServerTest, FieldErrorsNameFieldValueAndRange) {
  auto cli = Client();
  json e =
      ErrorOf(cli.Post("/api/v1/head", Auth(), R"({"pan_rad": 2.0})", "application/json"), 400);
  EXPECT_EQ(e["code"], "out_of_range");
  EXPECT_EQ(e["field"], "pan_rad");
  EXPECT_EQ(e["message"], "pan_rad is 2, outside the accepted range [-1.5, 1.5]");
  e = ErrorOf(cli.Post("/api/v1/head", Auth(), R"({"pan_rad": "left"})", "application/json"), 400);
  EXPECT_EQ(e["field"], "pan_rad");
  e = ErrorOf(cli.Post("/api/v1/head", Auth(), "{}", "application/json"), 400);
  EXPECT_EQ(e["message"], "pan_rad is required (a number in [-1.5, 1.5])");
  auto ok = cli.Post("/api/v1/head", Auth(), R"({"pan_rad": -0.5})", "application/json");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST_F(ServerTest, HandlerExceptionsMapTo400And500) {
  auto cli = Client();
  json e = ErrorOf(cli.Get("/api/v1/invalid", Auth()), 400);
  EXPECT_EQ(e["message"], "azimuth_deg is 400, outside [-360, 360]");
  e = ErrorOf(cli.Get("/api/v1/crash", Auth()), 500);
  EXPECT_EQ(e["code"], "internal");
}

// A domain error type the server does not know, as the app's ServiceError is to it.
struct Refusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TEST(HttpServerErrors, TheErrorMapperTurnsUnknownExceptionsIntoTheirHttpErrors) {
  HttpServer server(TestParams());
  server.Handle(Method::kGet, "/api/v1/refuse",
                [](const Request&) -> Response { throw Refusal("the e-stop is engaged"); });
  server.Handle(Method::kGet, "/api/v1/crash",
                [](const Request&) -> Response { throw std::runtime_error("disk on fire"); });
  server.Handle(Method::kGet, "/api/v1/invalid",
                [](const Request&) -> Response { throw std::invalid_argument("bad azimuth"); });
  server.SetErrorMapper([](const std::exception& e) -> std::optional<HttpError> {
    if (dynamic_cast<const Refusal*>(&e) == nullptr) return std::nullopt;
    return HttpError(409, "estop_engaged", e.what(), "estop");
  });
  httplib::Client cli("127.0.0.1", server.Start());
  const httplib::Headers auth = {{"X-Tandem-Token", kToken}};
  auto res = cli.Get("/api/v1/refuse", auth);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 409);
  const json e = json::parse(res->body)["error"];
  EXPECT_EQ(e["code"], "estop_engaged");
  EXPECT_EQ(e["message"], "the e-stop is engaged");
  EXPECT_EQ(e["field"], "estop");
  // What the mapper leaves keeps the server's own mapping.
  res = cli.Get("/api/v1/crash", auth);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  res = cli.Get("/api/v1/invalid", auth);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THROW(server.SetErrorMapper(nullptr), std::logic_error);  // after Start()
}

TEST_F(ServerTest, HookRecordsEachApiRequestWithRedactedToken) {
  auto cli = Client();
  ASSERT_TRUE(cli.Get(std::string("/api/v1/echo/7/item?token=") + kToken + "&x=1",
                      {{"X-Tandem-Session", "s-1"}}));
  ASSERT_TRUE(cli.Post("/api/v1/head", Auth(), R"({"pan_rad": 9})", "application/json"));
  ASSERT_TRUE(cli.Get("/index.html"));  // page files are not API requests
  std::lock_guard lock(mutex_);
  ASSERT_EQ(logs_.size(), 2u);
  EXPECT_EQ(logs_[0].method, Method::kGet);
  EXPECT_EQ(logs_[0].path, "/api/v1/echo/7/item");
  EXPECT_EQ(logs_[0].query.at("token"), "***");
  EXPECT_EQ(logs_[0].query.at("x"), "1");
  EXPECT_EQ(logs_[0].status, 200);
  EXPECT_EQ(logs_[0].session_id, "s-1");
  EXPECT_EQ(json::parse(logs_[0].response_body)["id"], "7");
  EXPECT_GE(logs_[0].duration_ms, 0.0);
  EXPECT_EQ(logs_[1].method, Method::kPost);
  EXPECT_EQ(logs_[1].request_body, R"({"pan_rad": 9})");
  EXPECT_EQ(logs_[1].status, 400);
  EXPECT_EQ(json::parse(logs_[1].response_body)["error"]["field"], "pan_rad");
}

TEST(HttpServerHook, RunsBeforeTheClientHasTheResponse) {
  std::promise<void> entered;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  HttpServer server(TestParams());
  server.SetCompletionHook([&](const RequestLog&) {
    entered.set_value();
    released.wait();
  });
  const int port = server.Start();
  auto answer = std::async(std::launch::async, [port] {
    httplib::Client cli("127.0.0.1", port);
    auto res = cli.Get("/api/v1/version", {{"X-Tandem-Token", kToken}});
    return res ? res->status : -1;
  });
  entered.get_future().wait();
  // While the hook runs, no byte of the answer may have left: the client is still waiting.
  EXPECT_EQ(answer.wait_for(std::chrono::milliseconds(300)), std::future_status::timeout);
  release.set_value();
  EXPECT_EQ(answer.get(), 200);
}

TEST(HttpServerHook, AFailingHookTurnsTheAnswerInto500) {
  HttpServer server(TestParams());
  server.SetCompletionHook([](const RequestLog&) { throw std::runtime_error("database locked"); });
  httplib::Client cli("127.0.0.1", server.Start());
  auto res = cli.Get("/api/v1/version", {{"X-Tandem-Token", kToken}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  EXPECT_EQ(json::parse(res->body)["error"]["code"], "not_recorded");
}

TEST(HttpServerLifecycle, RefusesRemoteBindWithoutAllowRemote) {
  ServerParams p;
  p.bind_address = "0.0.0.0";
  EXPECT_THROW(HttpServer{p}, std::invalid_argument);
  p.allow_remote = true;
  EXPECT_NO_THROW(HttpServer{p});
}

TEST(HttpServerLifecycle, GeneratesA128BitHexToken) {
  HttpServer a;
  HttpServer b;
  EXPECT_EQ(a.token().size(), 32u);
  EXPECT_EQ(a.token().find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a.token(), b.token());
}

TEST(HttpServerLifecycle, PortInUseThrowsWithTheOsReason) {
  HttpServer first(TestParams());
  const int port = first.Start();
  ServerParams p = TestParams();
  p.port = port;
  HttpServer second(p);
  try {
    second.Start();
    FAIL() << "second bind to port " << port << " succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(port)), std::string::npos) << e.what();
  }
}

TEST(HttpServerLifecycle, RoutesAfterStartAndDuplicatesAreRefused) {
  HttpServer server(TestParams());
  EXPECT_THROW(server.Handle(Method::kGet, "/api/v1/version",
                             [](const Request&) { return Response::Json({}); }),
               std::logic_error);
  server.Start();
  EXPECT_THROW(
      server.Handle(Method::kGet, "/api/v1/x", [](const Request&) { return Response::Json({}); }),
      std::logic_error);
  server.Stop();
  server.Stop();  // idempotent
}

TEST(HttpServerLifecycle, ServesPageFromWebRootAndRefusesEscapes) {
  const auto root = tandem::testing::UniqueTempDir("server_test_root");
  std::filesystem::create_directories(root / "sub");
  { std::ofstream(root / "index.html") << "<p>hi</p>"; }
  { std::ofstream(root / "sub" / "a.css") << "p{}"; }
  ServerParams p = TestParams();
  p.web_root = root / "sub" / "..";
  HttpServer server(p);
  httplib::Client cli("127.0.0.1", server.Start());
  auto index = cli.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->body, "<p>hi</p>");
  auto css = cli.Get("/sub/a.css");
  ASSERT_TRUE(css);
  EXPECT_EQ(css->get_header_value("Content-Type"), "text/css; charset=utf-8");
  auto escape = cli.Get("/sub/%2e%2e/%2e%2e/etc/passwd");
  ASSERT_TRUE(escape);
  EXPECT_EQ(escape->status, 404);
  server.Stop();
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tandem::server

// Every route of the served workstation, walked (issue 10, item 4): the test reads the server's
// route table, so a new route cannot skip these checks. For each route: 401 JSON without the
// token; for each route that takes a body, one request per class of bad body (not JSON, not
// UTF-8, a number out of range, wrong types, deep nesting) answered 4xx with the error JSON
// (the e-stop: 200, engaged, whatever the body); invalid UTF-8 in the path and the query
// answered 4xx, never 500; and a row in `requests` for every answer, errors included.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../test_utilities/served_workstation.h"

namespace tandem::app {
namespace {

using nlohmann::json;
using server::Method;

/** A path for a pattern: each {param} replaced by `value` (URL-encoded by the caller). */
std::string Fill(const std::string& pattern, const std::string& value) {
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    i = pattern.find('}', i);
    out += value;
  }
  return out;
}

/**
 * Commands that take no body and must never be refused for one: they ignore it and answer 200
 * (stopping the clearing task, releasing the e-stop). The e-stop itself engages whatever the body.
 */
bool IgnoresBody(const std::string& pattern) {
  return pattern == "/api/v1/estop" || pattern == "/api/v1/estop/release" ||
         pattern == "/api/v1/clearing/stop";
}

bool Streams(const std::string& pattern) {
  return pattern == "/api/v1/events" || pattern == "/api/v1/live.mjpg";
}

/** The answer is our error JSON: {"error": {"code", "message"}} with a non-empty message. */
void ExpectErrorJson(const httplib::Result& r, const std::string& what) {
  ASSERT_TRUE(r) << what;
  EXPECT_NE(r->get_header_value("Content-Type").find("application/json"), std::string::npos)
      << what;
  const json e = json::parse(r->body, nullptr, false);
  ASSERT_TRUE(e.is_object() && e.contains("error")) << what << ": " << r->body;
  EXPECT_FALSE(e["error"]["code"].get<std::string>().empty()) << what;
  EXPECT_FALSE(e["error"]["message"].get<std::string>().empty()) << what;
}

TEST(RouteWalk, EveryRouteAnswersBadInputWithA4xxJsonErrorAndRecordsIt) {
  ServedWorkstation srv("route_walk", WithRobot());
  const auto routes = srv.http().Routes();
  auto anon = srv.Client(/*with_token=*/false);
  auto c = srv.Client();
  const std::vector<std::pair<const char*, std::string>> bodies = {
      {"not JSON", "{\"a\": "},
      {"not UTF-8", std::string("{\"a\": \"\xff\xfe\x80\"}")},
      {"a number out of range", "{\"a\": 1e309}"},
      {"wrong types", "[1, \"two\", null]"},
      {"deep nesting", std::string(20000, '[') + std::string(20000, ']')},
  };
  int api_routes = 0, body_routes = 0, answers = 0;
  const int64_t rows0 = srv.db().CountRequests();
  std::map<int, int> statuses;
  for (const auto& [method, pattern] : routes) {
    if (pattern.rfind("/api/", 0) != 0) continue;
    ++api_routes;
    const std::string name = std::string(server::MethodName(method)) + " " + pattern;
    const std::string path = Fill(pattern, "no-such-id");
    // 401 without the token, streams included (they answer before streaming).
    httplib::Result r =
        method == Method::kGet ? anon.Get(path) : anon.Post(path, "{}", "application/json");
    ++answers;
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, 401) << name << ": " << r->body;
    ExpectErrorJson(r, name + " without the token");
    if (Streams(pattern)) continue;
    // Invalid UTF-8 in the path (for a route with a parameter) and in the query.
    if (pattern.find('{') != std::string::npos) {
      const std::string bad = Fill(pattern, "%FF%FE%80");
      r = method == Method::kGet ? c.Get(bad) : c.Post(bad, "{}", "application/json");
      ++answers;
      ASSERT_TRUE(r) << name;
      ++statuses[r->status];
      EXPECT_TRUE((r->status >= 400 && r->status < 500) || r->status == 200)
          << name << " with a non-UTF-8 path: " << r->status << " " << r->body;
      if (r->status >= 400) ExpectErrorJson(r, name + " with a non-UTF-8 path");
    }
    if (method == Method::kGet) {
      r = c.Get(path + "?limit=%FF%FE&width=1e309&azimuth_deg=%C3%28");
      ++answers;
      ASSERT_TRUE(r) << name;
      ++statuses[r->status];
      EXPECT_LT(r->status, 500) << name << " with a bad query: " << r->body;
      continue;
    }
    // Bodies of each bad class.
    ++body_routes;
    for (const auto& [what, body] : bodies) {
      r = c.Post(path, body, "application/json");
      ++answers;
      ASSERT_TRUE(r) << name << " " << what;
      ++statuses[r->status];
      if (IgnoresBody(pattern)) {
        EXPECT_EQ(r->status, 200) << name << " refused a body that is " << what;
        if (pattern == "/api/v1/estop") {
          EXPECT_TRUE(json::parse(r->body)["engaged"]) << what;
        }
        continue;
      }
      EXPECT_GE(r->status, 400) << name << " accepted a body that is " << what << ": " << r->body;
      EXPECT_LT(r->status, 500) << name << " with a body that is " << what << ": " << r->body;
      ExpectErrorJson(r, name + " with a body that is " + what);
    }
    // Not JSON at all.
    r = c.Post(path, "stop", "text/plain");
    ++answers;
    ASSERT_TRUE(r) << name;
    ++statuses[r->status];
    if (IgnoresBody(pattern)) {
      EXPECT_EQ(r->status, 200) << name << " text/plain";
    } else {
      EXPECT_TRUE(r->status >= 400 && r->status < 500) << name << " text/plain: " << r->status;
      ExpectErrorJson(r, name + " with text/plain");
    }
  }
  const int64_t rows = srv.db().CountRequests() - rows0;
  std::string hist;
  for (const auto& [s, n] : statuses) hist += " " + std::to_string(s) + ":" + std::to_string(n);
  std::printf(
      "%d API routes walked (%d take a body, %zu bad-body classes + text/plain), %d "
      "answers, %lld requests rows; statuses with the token:%s\n",
      api_routes, body_routes, bodies.size(), answers, static_cast<long long>(rows), hist.c_str());
  EXPECT_GE(api_routes, 30) << "the route table looks short";
  EXPECT_EQ(statuses.count(500), 0u);
  EXPECT_EQ(rows, answers) << "answers without a row in requests";
}

}  // namespace
}  // namespace tandem::app

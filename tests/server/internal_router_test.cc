// Router matching, auth helpers and request-field validation (no sockets).
#include "server/internal_router.h"

#include <gtest/gtest.h>

#include "server/internal_auth.h"
#include "server/internal_static_files.h"
#include "server/request_fields.h"

namespace tandem::server::internal {
namespace {

Handler Named(std::string name) {
  return [name](const Request&) { return Response::Bytes("text/plain", name); };
}

TEST(Router, MatchesLiteralAndParamSegments) {
  Router router;
  router.Add(Method::kGet, "/api/v1/snapshots/{id}", Named("one"));
  router.Add(Method::kGet, "/api/v1/snapshots/{id}/color.jpg", Named("color"));
  router.Add(Method::kGet, "/api/v1/snapshots/latest", Named("latest"));
  router.Add(Method::kPost, "/api/v1/snapshots", Named("create"));
  auto r = router.Find(Method::kGet, "/api/v1/snapshots/17/color.jpg");
  ASSERT_EQ(r.outcome, Router::Outcome::kFound);
  EXPECT_EQ((*r.handler)(Request{}).body, "color");
  EXPECT_EQ(r.path_params.at("id"), "17");
  // A literal beats a parameter regardless of registration order.
  r = router.Find(Method::kGet, "/api/v1/snapshots/latest");
  EXPECT_EQ((*r.handler)(Request{}).body, "latest");
  EXPECT_TRUE(r.path_params.empty());
  r = router.Find(Method::kGet, "/api/v1/snapshots");
  EXPECT_EQ(r.outcome, Router::Outcome::kWrongMethod);
  ASSERT_EQ(r.allowed.size(), 1u);
  EXPECT_EQ(r.allowed[0], Method::kPost);
  EXPECT_EQ(router.Find(Method::kGet, "/api/v1/snapshots/").outcome, Router::Outcome::kNotFound);
  EXPECT_EQ(router.Find(Method::kGet, "/api/v1/other").outcome, Router::Outcome::kNotFound);
}

TEST(Router, RejectsBadAndDuplicatePatterns) {
  Router router;
  EXPECT_THROW(router.Add(Method::kGet, "api/v1", Named("x")), std::invalid_argument);
  EXPECT_THROW(router.Add(Method::kGet, "/a/{id}.jpg", Named("x")), std::invalid_argument);
  router.Add(Method::kGet, "/a/{id}", Named("x"));
  EXPECT_THROW(router.Add(Method::kGet, "/a/{id}", Named("y")), std::logic_error);
}

TEST(Auth, ConstantTimeEqualsAndCookies) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abcd"));
  const auto cookies = ParseCookies("a=1; tandem_token = t0k ;b=");
  EXPECT_EQ(cookies.at("a"), "1");
  EXPECT_EQ(cookies.at("tandem_token"), "t0k");
  EXPECT_EQ(cookies.at("b"), "");
  EXPECT_EQ(BearerToken("Bearer xyz"), "xyz");
  EXPECT_FALSE(BearerToken("Basic xyz"));
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackAddress("::1"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackAddress("192.168.1.5"));
  EXPECT_EQ(RandomHex(16).size(), 32u);
}

TEST(StaticFiles, ContentTypes) {
  EXPECT_EQ(ContentTypeFor("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(ContentTypeFor("views/live_view.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(ContentTypeFor("favicon.svg"), "image/svg+xml");
  EXPECT_EQ(ContentTypeFor("x.bin"), "application/octet-stream");
}

TEST(RequestFields, QueryNumbersAreParsedAndBounded) {
  Request r;
  r.query = {{"azimuth_deg", "45.5"}, {"width", "640"}, {"bad", "12abc"}, {"frac", "1.5"}};
  EXPECT_DOUBLE_EQ(QueryNumber(r, "azimuth_deg", 0, -360, 360), 45.5);
  EXPECT_DOUBLE_EQ(QueryNumber(r, "missing", 7, 0, 10), 7);
  EXPECT_EQ(QueryInt(r, "width", 320, 16, 4096), 640);
  try {
    QueryNumber(r, "bad", 0, 0, 100);
    FAIL();
  } catch (const HttpError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.field(), "bad");
  }
  EXPECT_THROW(QueryInt(r, "frac", 0, 0, 10), HttpError);
  EXPECT_THROW(QueryInt(r, "width", 0, 16, 320), HttpError);
}

TEST(RequestFields, BodyFields) {
  const nlohmann::json body = {{"noise", true}, {"name", "cup"}, {"x", nullptr}};
  EXPECT_EQ(OptionalBool(body, "noise"), true);
  EXPECT_EQ(OptionalBool(body, "absent"), std::nullopt);
  EXPECT_THROW(OptionalBool(body, "name"), HttpError);
  EXPECT_EQ(RequireString(body, "name"), "cup");
  EXPECT_EQ(OptionalNumber(body, "x", 0, 1), std::nullopt);
  EXPECT_THROW(RequireString(body, "noise"), HttpError);
}

}  // namespace
}  // namespace tandem::server::internal

// The services' one error type and its one mapping to HTTP (app/service_http.h): each kind
// has its status, the error keeps its code word and field, and other exceptions pass.
#include "app/service_http.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace tandem::app {
namespace {

TEST(ServiceHttp, EachKindHasItsStatusAndDefaultCode) {
  struct Row {
    ErrorKind kind;
    int status;
    const char* code;
  };
  const Row rows[] = {
      {ErrorKind::kBadInput, 400, "invalid_field"}, {ErrorKind::kTooLarge, 413, "too_large"},
      {ErrorKind::kNotFound, 404, "not_found"},     {ErrorKind::kConflict, 409, "conflict"},
      {ErrorKind::kInfeasible, 422, "infeasible"},  {ErrorKind::kBusy, 429, "busy"}};
  for (const Row& row : rows) {
    const auto http = ServiceHttpError(ServiceError(row.kind, "rect", "rect: too wide"));
    ASSERT_TRUE(http) << row.code;
    EXPECT_EQ(http->status(), row.status) << row.code;
    EXPECT_EQ(http->code(), row.code);
    EXPECT_EQ(http->field(), "rect");
    EXPECT_STREQ(http->what(), "rect: too wide");
  }
}

TEST(ServiceHttp, KeepsTheCodeWordAndLeavesAnEmptyFieldOut) {
  const auto http =
      ServiceHttpError(ServiceError(ErrorKind::kConflict, "", "e-stop engaged", "estop_engaged"));
  ASSERT_TRUE(http);
  EXPECT_EQ(http->status(), 409);
  EXPECT_EQ(http->code(), "estop_engaged");
  EXPECT_FALSE(http->field().has_value());
  const auto busy = ServiceHttpError(ServiceError(ErrorKind::kBusy, "", "full", "queue_full"));
  ASSERT_TRUE(busy);
  EXPECT_EQ(busy->status(), 429);
  EXPECT_EQ(busy->code(), "queue_full");
}

TEST(ServiceHttp, OtherExceptionsAreLeftToTheServer) {
  EXPECT_FALSE(ServiceHttpError(std::runtime_error("disk on fire")));
  EXPECT_FALSE(ServiceHttpError(std::invalid_argument("bad")));
}

}  // namespace
}  // namespace tandem::app

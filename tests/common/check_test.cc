#include "common/check.h"

#include <gtest/gtest.h>

#include "common/cancel.h"

namespace tandem {
namespace {

TEST(Demand, ThrowsWithConditionAndDetail) {
  EXPECT_NO_THROW(TANDEM_DEMAND(1 + 1 == 2));
  try {
    const int n = 3;
    TANDEM_DEMAND_MSG(n < 2, "n=" << n);
    FAIL();
  } catch (const InvariantError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("n < 2"), std::string::npos) << what;
    EXPECT_NE(what.find("n=3"), std::string::npos) << what;
  }
}

TEST(CancelToken, SharedFlag) {
  CancelToken never;
  never.Cancel();
  EXPECT_FALSE(never.cancelled());
  const CancelToken t = CancelToken::Make();
  const CancelToken copy = t;
  EXPECT_FALSE(copy.cancelled());
  t.Cancel();
  EXPECT_TRUE(copy.cancelled());
}

}  // namespace
}  // namespace tandem

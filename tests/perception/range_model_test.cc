#include "perception/range_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tandem::perception {
namespace {

TEST(RangeHistogram, CostIsMinusLogSmoothedFrequency) {
  // [1, 2] m in 0.5 m bins: 3 bins. Counts 3, 1, 0 plus a prior of 1 each: total 7.
  RangeHistogram h(1.0, 2.0, 0.5, 1.0);
  ASSERT_EQ(h.bins(), 3);
  for (int i = 0; i < 3; ++i) h.Add(1.2f);
  h.Add(1.7f);
  h.Finalize();
  EXPECT_NEAR(h.Cost(1.2f), -std::log(4.0 / 7.0), 1e-6);
  EXPECT_NEAR(h.Cost(1.7f), -std::log(2.0 / 7.0), 1e-6);
  EXPECT_NEAR(h.Cost(2.0f), -std::log(1.0 / 7.0), 1e-6);
  EXPECT_NEAR(h.Cost(0.5f), h.Cost(1.2f), 1e-9) << "below the range goes to the first bin";
  EXPECT_NEAR(h.Probability(1.2f), 4.0 / 7.0, 1e-6);
}

TEST(RangeHistogram, WeightsCountAsSamples) {
  RangeHistogram h(0.0, 1.0, 0.5, 1.0);
  h.Add(0.1f, 3.0f);
  h.Finalize();
  EXPECT_NEAR(h.Cost(0.1f), -std::log(4.0 / 6.0), 1e-6);
}

TEST(RangeHistogram, RejectsBadLimits) {
  EXPECT_THROW(RangeHistogram(2.0, 1.0, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(RangeHistogram(0.0, 1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RangeHistogram(0.0, 1.0, 0.1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::perception

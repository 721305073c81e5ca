#include "perception/color_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace tandem::perception {
namespace {

const double kLog2Pi = std::log(2.0 * M_PI);

TEST(ColorGmm, OneComponentCostHandChecked) {
  // Samples (0,0,0) and (2,0,0): mean (1,0,0), ML covariance diag(1,0,0); with the floor of
  // 1: diag(2,1,1), det 2. Cost at the mean = 0.5 ln 2 + 1.5 ln(2 pi) = 3.10338; at (3,0,0)
  // add 0.5 * 2^2 / 2 = 1.
  GmmAccumulator acc(1);
  const float a[3] = {0, 0, 0}, b[3] = {2, 0, 0};
  acc.Add(0, a);
  acc.Add(0, b);
  const ColorGmm gmm = ColorGmm::Fit(acc, 1.0);
  ASSERT_EQ(gmm.components(), 1);
  EXPECT_NEAR(gmm.mean(0).x(), 1.0, 1e-9);
  const float at_mean[3] = {1, 0, 0}, off[3] = {3, 0, 0};
  uint8_t k = 9;
  EXPECT_NEAR(gmm.Cost(at_mean, &k), 0.5 * std::log(2.0) + 1.5 * kLog2Pi, 1e-5);
  EXPECT_EQ(k, 0);
  EXPECT_NEAR(gmm.Cost(off, nullptr), 1.0 + 0.5 * std::log(2.0) + 1.5 * kLog2Pi, 1e-5);
}

TEST(ColorGmm, ComponentWeightEntersAsMinusLogPi) {
  // Component 0: three samples at 0 (covariance 0 + floor 1 = identity); component 1: one at
  // 100. Cost at 0 = -ln(3/4) + 1.5 ln(2 pi) = 3.04449, assigned to component 0.
  GmmAccumulator acc(2);
  const float zero[3] = {0, 0, 0}, far[3] = {100, 100, 100};
  for (int i = 0; i < 3; ++i) acc.Add(0, zero);
  acc.Add(1, far);
  const ColorGmm gmm = ColorGmm::Fit(acc, 1.0);
  uint8_t k = 9;
  EXPECT_NEAR(gmm.Cost(zero, &k), -std::log(0.75) + 1.5 * kLog2Pi, 1e-5);
  EXPECT_EQ(k, 0);
  EXPECT_NEAR(gmm.Cost(far, &k), -std::log(0.25) + 1.5 * kLog2Pi, 1e-5);
  EXPECT_EQ(k, 1);
  // The whole mixture is at most the assigned component's term.
  EXPECT_LE(gmm.MixtureCost(zero, nullptr), gmm.Cost(zero, nullptr) + 1e-6);
}

TEST(ColorGmm, EmptyStatisticsGiveAnEmptyModel) {
  EXPECT_TRUE(ColorGmm::Fit(GmmAccumulator(5), 1.0).empty());
}

TEST(ColorGmm, CostBatchAgreesWithCostPixelByPixel) {
  // Five components fitted to pseudo-random colors; every batch length up to kBatch, so the
  // lanes' padding and the last partial lane group are covered.
  std::vector<float> rgb(3 * 200);
  uint32_t state = 12345;
  for (float& c : rgb) {
    state = state * 1664525u + 1013904223u;
    c = static_cast<float>(state >> 24);
  }
  GmmAccumulator acc(5);
  for (size_t i = 0; i < rgb.size() / 3; ++i) acc.Add(static_cast<int>(i % 5), &rgb[3 * i]);
  const ColorGmm gmm = ColorGmm::Fit(acc, 1.0);
  ASSERT_EQ(gmm.components(), 5);
  for (int n : {0, 1, 3, 4, 5, 17, ColorGmm::kBatch}) {
    float cost[ColorGmm::kBatch];
    uint8_t comp[ColorGmm::kBatch];
    gmm.CostBatch(&rgb[3 * 7], n, cost, comp);
    for (int i = 0; i < n; ++i) {
      uint8_t k = 99;
      EXPECT_EQ(cost[i], gmm.Cost(&rgb[3 * (7 + i)], &k)) << "n " << n << " pixel " << i;
      EXPECT_EQ(comp[i], k) << "n " << n << " pixel " << i;
    }
  }
}

TEST(InitialComponents, SplitsSeparatedClustersAlongTheWidestAxis) {
  const float rgb[] = {0, 0, 0, 1, 0, 0, 200, 0, 0, 201, 0, 0};
  uint8_t comp[4];
  InitialComponents(rgb, nullptr, 4, 2, comp);
  EXPECT_EQ(comp[0], comp[1]);
  EXPECT_EQ(comp[2], comp[3]);
  EXPECT_NE(comp[0], comp[2]);
}

}  // namespace
}  // namespace tandem::perception

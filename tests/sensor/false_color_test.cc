#include "sensor/false_color.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>

namespace tandem::sensor {
namespace {

TEST(FalseColorDepth, MissingIsBlackEndsAreBlueAndRed) {
  DepthImage d(3, 1, 1);
  d.at(0, 0) = 0.0f;
  d.at(1, 0) = 0.5f;
  d.at(2, 0) = 9.0f;  // clamped to max
  const ImageRgb8 c = FalseColorDepth(d, 0.5, 4.0);
  EXPECT_EQ(c.at(0, 0, 0) + c.at(0, 0, 1) + c.at(0, 0, 2), 0);
  EXPECT_GT(c.at(1, 0, 2), c.at(1, 0, 0));  // near: blue dominates
  EXPECT_GT(c.at(2, 0, 0), c.at(2, 0, 2));  // far: red dominates
  EXPECT_THROW(FalseColorDepth(d, 2.0, 1.0), std::invalid_argument);
}

TEST(FalseColorDepth, NeighbouringDepthsGetNearbyColors) {
  DepthImage d(256, 1, 1);
  for (int u = 0; u < 256; ++u) {
    d.at(u, 0) = 1.0f + u / 255.0f;
  }
  const ImageRgb8 c = FalseColorDepth(d, 1.0, 2.0);
  for (int u = 1; u < 256; ++u) {
    int diff = 0;
    for (int ch = 0; ch < 3; ++ch) {
      diff += std::abs(c.at(u, 0, ch) - c.at(u - 1, 0, ch));
    }
    EXPECT_LE(diff, 40) << "jump at " << u;  // smooth: no seams in the map
  }
}

TEST(LabelColors, ZeroIsBlackOthersDistinct) {
  LabelImage l(64, 1, 1);
  for (int u = 0; u < 64; ++u) {
    l.at(u, 0) = static_cast<uint16_t>(u);
  }
  const ImageRgb8 c = LabelColors(l);
  EXPECT_EQ(c.at(0, 0, 0) + c.at(0, 0, 1) + c.at(0, 0, 2), 0);
  std::set<std::tuple<int, int, int>> seen;
  for (int u = 1; u < 64; ++u) {
    seen.emplace(c.at(u, 0, 0), c.at(u, 0, 1), c.at(u, 0, 2));
    EXPECT_GT(c.at(u, 0, 0) + c.at(u, 0, 1) + c.at(u, 0, 2), 100) << "label " << u << " too dark";
  }
  EXPECT_EQ(seen.size(), 63u);
}

}  // namespace
}  // namespace tandem::sensor

namespace tandem::sensor {
namespace {

TEST(ValidDepthRange, IgnoresMissingReadings) {
  DepthImage d(4, 1, 1, 0.0f);
  d.at(1, 0) = 1.25f;
  d.at(2, 0) = 3.5f;
  d.at(3, 0) = std::numeric_limits<float>::quiet_NaN();
  const auto [lo, hi] = ValidDepthRange(d);
  EXPECT_FLOAT_EQ(lo, 1.25f);
  EXPECT_FLOAT_EQ(hi, 3.5f);
  const auto [elo, ehi] = ValidDepthRange(DepthImage(3, 3, 1, 0.0f));
  EXPECT_EQ(elo, 0.0);
  EXPECT_EQ(ehi, 1.0);
}

}  // namespace
}  // namespace tandem::sensor

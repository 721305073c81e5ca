// The terms of paper 000, eqs. (1)-(8), on tiny hand-checked levels.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "perception/internal_graph_level.h"
#include "perception/internal_lanes.h"

namespace tandem::perception::internal {
namespace {

const double kLog2Pi = std::log(2.0 * M_PI);

GraphLevel TinyLevel(int w, int h, std::vector<float> rgb, std::vector<float> depth,
                     SegmentationMode mode) {
  GraphLevel l;
  l.width = w;
  l.height = h;
  l.mode = mode;
  l.use_range = !depth.empty();
  l.rgb = std::move(rgb);
  l.depth_m = std::move(depth);
  l.hard.assign(l.size(), kSoft);
  l.fg.assign(l.size(), 0);
  return l;
}

TEST(Lanes, ExpMatchesStdExpToAboutTwoUlps) {
  std::vector<float> v;
  for (float x = 0.0f; x <= 100.0f; x += 0.0137f) v.push_back(x);
  std::vector<float> e = v;
  ExpNegativeScaled(1.0f, e.data(), e.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const double want = std::exp(-static_cast<double>(v[i]));
    if (v[i] > 87.0f) {
      EXPECT_EQ(e[i], 0.0f) << v[i];
    } else {
      EXPECT_NEAR(e[i] / want, 1.0, 3e-7) << "exp(-" << v[i] << ")";
    }
  }
}

TEST(BoundaryTerm, ColorUsesBetaFromTheContrast) {
  // One pair, |dc|^2 = 100: beta_c = 1 / (2 * 100); B_c = exp(-0.5); weight gamma * B_c.
  GraphLevel l = TinyLevel(2, 1, {0, 0, 0, 10, 0, 0}, {}, SegmentationMode::kColor);
  BuildBoundaryTerms(50.0, false, &l);
  EXPECT_NEAR(l.nlink[0], 50.0 * std::exp(-0.5), 1e-4);
}

TEST(BoundaryTerm, RangeAndTheL2Combination) {
  // |dd| = 0.5 m: beta_d = 1 / (2 * 0.5); B_d = exp(-0.5). Eq. (8): sqrt(B_c^2 + B_d^2).
  const std::vector<float> rgb = {0, 0, 0, 10, 0, 0};
  GraphLevel both = TinyLevel(2, 1, rgb, {1.0f, 1.5f}, SegmentationMode::kColorRange);
  BuildBoundaryTerms(50.0, false, &both);
  EXPECT_NEAR(both.nlink[0], 50.0 * std::sqrt(2.0) * std::exp(-0.5), 1e-4);
  GraphLevel range = TinyLevel(2, 1, rgb, {1.0f, 1.5f}, SegmentationMode::kRange);
  BuildBoundaryTerms(50.0, false, &range);
  EXPECT_NEAR(range.nlink[0], 50.0 * std::exp(-0.5), 1e-4);
  // A pixel without depth: the pair keeps the color term alone.
  GraphLevel missing = TinyLevel(2, 1, rgb, {1.0f, 0.0f}, SegmentationMode::kColorRange);
  BuildBoundaryTerms(50.0, false, &missing);
  EXPECT_NEAR(missing.nlink[0], 50.0 * std::exp(-0.5), 1e-4);
}

TEST(BoundaryTerm, DepthLedTakesTheDepthTermAsFarAsBothDepthsAreReliable) {
  // B_c = B_d = exp(-0.5) as above. Reliable depths: B_d alone; reliability 0.25 (the smaller
  // of the pair): 0.25 B_d + 0.75 eq. (8).
  const std::vector<float> rgb = {0, 0, 0, 10, 0, 0};
  const double b = std::exp(-0.5);
  GraphLevel led = TinyLevel(2, 1, rgb, {1.0f, 1.5f}, SegmentationMode::kColorRange);
  led.depth_weight = {1.0f, 1.0f};
  BuildBoundaryTerms(50.0, true, &led);
  EXPECT_NEAR(led.nlink[0], 50.0 * b, 1e-4);
  GraphLevel mixed = TinyLevel(2, 1, rgb, {1.0f, 1.5f}, SegmentationMode::kColorRange);
  mixed.depth_weight = {1.0f, 0.25f};
  BuildBoundaryTerms(50.0, true, &mixed);
  EXPECT_NEAR(mixed.nlink[0], 50.0 * (0.25 * b + 0.75 * std::sqrt(2.0) * b), 1e-4);
  // Off: eq. (8) whatever the reliability.
  GraphLevel off = TinyLevel(2, 1, rgb, {1.0f, 1.5f}, SegmentationMode::kColorRange);
  off.depth_weight = {1.0f, 1.0f};
  BuildBoundaryTerms(50.0, false, &off);
  EXPECT_NEAR(off.nlink[0], 50.0 * std::sqrt(2.0) * b, 1e-4);
  // A missing depth keeps the color term alone either way.
  GraphLevel missing = TinyLevel(2, 1, rgb, {1.0f, 0.0f}, SegmentationMode::kColorRange);
  missing.depth_weight = {1.0f, 0.0f};
  BuildBoundaryTerms(50.0, true, &missing);
  EXPECT_NEAR(missing.nlink[0], 50.0 * b, 1e-4);
}

TEST(BoundaryTerm, EightNeighbourhoodDiagonalsWeighOneOverSqrt2) {
  // Uniform 2x2: no contrast, beta 0, B = 1. Right and down gamma, diagonals gamma / sqrt 2.
  GraphLevel l = TinyLevel(2, 2, std::vector<float>(12, 7.0f), {}, SegmentationMode::kColor);
  BuildBoundaryTerms(50.0, false, &l);
  EXPECT_NEAR(l.nlink[4 * 0 + 0], 50.0, 1e-4);            // (0,0)-(1,0)
  EXPECT_NEAR(l.nlink[4 * 0 + 2], 50.0, 1e-4);            // (0,0)-(0,1)
  EXPECT_NEAR(l.nlink[4 * 0 + 3], 50.0 / M_SQRT2, 1e-4);  // (0,0)-(1,1)
  EXPECT_NEAR(l.nlink[4 * 1 + 1], 50.0 / M_SQRT2, 1e-4);  // (1,0)-(0,1)
  EXPECT_GT(l.hard_cap, 2 * 50.0 + 2 * 50.0 / M_SQRT2);
}

Models HandModels() {
  // fg color: samples 0 and 2 in red -> cost 0.5 ln 2 + 1.5 ln 2pi at red 1 (color_model_test);
  // bg color: samples 100 and 102 -> the same plus 0.5 * 100^2 / 2 at red 1.
  Models m;
  GmmAccumulator fg(1), bg(1);
  const float a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, c[3] = {100, 0, 0}, d[3] = {102, 0, 0};
  fg.Add(0, a);
  fg.Add(0, b);
  bg.Add(0, c);
  bg.Add(0, d);
  m.fg_color = ColorGmm::Fit(fg, 1.0);
  m.bg_color = ColorGmm::Fit(bg, 1.0);
  // fg depth: 3 of 4 samples at 1.2 m -> p = 4/7; bg: none there -> p = 1/7 (range_model_test).
  m.fg_range = RangeHistogram(1.0, 2.0, 0.5, 1.0);
  m.bg_range = m.fg_range;
  for (int i = 0; i < 3; ++i) m.fg_range.Add(1.2f);
  m.fg_range.Add(1.7f);
  for (int i = 0; i < 3; ++i) m.bg_range.Add(1.7f);
  m.bg_range.Add(2.0f);
  m.fg_range.Finalize();
  m.bg_range.Finalize();
  return m;
}

TEST(RegionalTerm, ColorRangeAndTheirL2Norm) {
  const Models m = HandModels();
  const double rc_fg = 0.5 * std::log(2.0) + 1.5 * kLog2Pi;
  const double rc_bg = rc_fg + 0.5 * 100.0 * 100.0 / 2.0;
  const double rd_fg = -std::log(4.0 / 7.0), rd_bg = -std::log(1.0 / 7.0);
  // Pixel 0 has depth 1.2 m, pixel 1 none.
  SegmentationParams paper;  // eq. (4): the L2 norm
  paper.range_sum = false;
  for (SegmentationMode mode : {SegmentationMode::kColorRange, SegmentationMode::kRange}) {
    GraphLevel l = TinyLevel(2, 1, {1, 0, 0, 1, 0, 0}, {1.2f, 0.0f}, mode);
    ComputeRegional(m, paper, &l);
    const bool both = mode == SegmentationMode::kColorRange;
    EXPECT_NEAR(l.cost_fg[0], both ? std::hypot(rc_fg, rd_fg) : rd_fg, 1e-3);  // eq. (4) / (3)
    EXPECT_NEAR(l.cost_bg[0], both ? std::hypot(rc_bg, rd_bg) : rd_bg, 1e-2);
    EXPECT_NEAR(l.cost_fg[1], rc_fg, 1e-4) << "no depth: the color term (2) alone";
    EXPECT_NEAR(l.cost_bg[1], rc_bg, 1e-2);
  }
  // The default (issue 13): the weighted sum, the depth's cost times its reliability.
  SegmentationParams sum;
  sum.color_weight = 0.5;
  sum.range_weight = 2.0;
  GraphLevel l = TinyLevel(2, 1, {1, 0, 0, 1, 0, 0}, {1.2f, 0.0f}, SegmentationMode::kColorRange);
  l.depth_weight = {0.5f, 0.0f};
  ComputeRegional(m, sum, &l);
  EXPECT_NEAR(l.cost_fg[0], 0.5 * rc_fg + 2.0 * 0.5 * rd_fg, 1e-3);
  EXPECT_NEAR(l.cost_bg[0], 0.5 * rc_bg + 2.0 * 0.5 * rd_bg, 1e-2);
  EXPECT_NEAR(l.cost_fg[1], rc_fg, 1e-4) << "no depth: the color term alone";
  GraphLevel color = TinyLevel(2, 1, {1, 0, 0, 1, 0, 0}, {}, SegmentationMode::kColor);
  ComputeRegional(m, SegmentationParams{}, &color);
  EXPECT_NEAR(color.cost_fg[0], rc_fg, 1e-4);
}

TEST(Energy, SumsRegionalTermsOfFreePixelsAndCutPairs) {
  // Eq. (1): E = R_fg(0) + R_bg(1) + gamma * B(0, 1) for labels (fg, bg).
  GraphLevel l = TinyLevel(2, 1, {0, 0, 0, 10, 0, 0}, {}, SegmentationMode::kColor);
  BuildBoundaryTerms(50.0, false, &l);
  l.cost_fg = {2.0f, 5.0f};
  l.cost_bg = {7.0f, 1.0f};
  l.fg = {1, 0};
  EXPECT_NEAR(Energy(l), 2.0 + 1.0 + 50.0 * std::exp(-0.5), 1e-4);
  l.hard[1] = kHardBg;  // a hard pixel's regional term is not part of E
  EXPECT_NEAR(Energy(l), 2.0 + 50.0 * std::exp(-0.5), 1e-4);
}

}  // namespace
}  // namespace tandem::perception::internal

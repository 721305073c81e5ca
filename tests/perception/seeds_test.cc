// The strokes' geodesic reach (internal_seeds.cc) on small hand-made levels.
#include <gtest/gtest.h>

#include <vector>

#include "perception/internal_graph_level.h"

namespace tandem::perception::internal {
namespace {

// w x h level, color gray 100 left of column `edge_x` and `right_gray` from it on; depth 1 m
// left of the edge and `right_depth_m` from it on; every pixel soft.
GraphLevel TwoRegions(int w, int h, int edge_x, float right_gray, float right_depth_m,
                      SegmentationMode mode) {
  GraphLevel l;
  l.width = w;
  l.height = h;
  l.mode = mode;
  l.use_range = mode != SegmentationMode::kColor;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float g = x < edge_x ? 100.0f : right_gray;
      l.rgb.insert(l.rgb.end(), {g, g, g});
      if (l.use_range) l.depth_m.push_back(x < edge_x ? 1.0f : right_depth_m);
    }
  }
  l.hard.assign(l.size(), kSoft);
  l.fg.assign(l.size(), 0);
  return l;
}

// A one-point stroke at (x, y) painted as a hard pixel, as RasterizeHard would.
Stroke Click(GraphLevel* l, int x, int y, StrokeLabel label) {
  l->hard[static_cast<size_t>(y) * l->width + x] =
      label == StrokeLabel::kForeground ? kHardFg : kHardBg;
  return {label, 0.5, {Eigen::Vector2d(x, y)}};
}

// A reach of 20 px and 10 nats, the default color and depth costs (0.5, 3000).
SegmentationParams Reach20() {
  SegmentationParams p;
  p.seed_radius_px = 20.0;
  p.seed_weight = 10.0;
  p.seed_color_cost = 0.5;
  p.seed_depth_cost = 3000.0;
  return p;
}

TEST(SeedBias, AClickReachesAlongItsColorAndStopsAtAnEdge) {
  const SegmentationParams p = Reach20();
  GraphLevel l = TwoRegions(30, 5, 10, 200.0f, 1.0f, SegmentationMode::kColor);
  const std::vector<Stroke> strokes = {Click(&l, 2, 2, StrokeLabel::kForeground)};
  std::vector<int> raised;
  AddSeedBias(strokes, 0, p, &l, &raised);
  ASSERT_EQ(l.seed_bg.size(), l.size());
  // Against the stroke's label: labelling background costs more; object costs nothing extra.
  const auto bg = [&](int x, int y) { return l.seed_bg[static_cast<size_t>(y) * 30 + x]; };
  EXPECT_FLOAT_EQ(bg(3, 2), 10.0f * (1.0f - 1.0f / 20.0f));  // one step away
  EXPECT_FLOAT_EQ(bg(9, 2), 10.0f * (1.0f - 7.0f / 20.0f));  // seven steps, same color
  EXPECT_GT(bg(9, 0), 0.0f);
  EXPECT_EQ(bg(10, 2), 0.0f) << "a step across 100 gray levels costs 86.6, beyond the radius";
  for (float f : l.seed_fg) EXPECT_EQ(f, 0.0f);
  EXPECT_FALSE(raised.empty());
  // Decreasing with distance, and never past the radius.
  EXPECT_GT(bg(4, 2), bg(8, 2));
}

TEST(SeedBias, RangeModeFollowsDepthNotColor) {
  const SegmentationParams p = Reach20();
  // Same color both sides, a 5 cm depth step at column 10: range mode stops there (150).
  GraphLevel range = TwoRegions(30, 3, 10, 100.0f, 1.05f, SegmentationMode::kRange);
  AddSeedBias({Click(&range, 2, 1, StrokeLabel::kBackground)}, 0, p, &range, nullptr);
  EXPECT_GT(range.seed_fg[1 * 30 + 9], 0.0f);
  EXPECT_EQ(range.seed_fg[1 * 30 + 10], 0.0f);
  // A color edge without a depth step does not stop it in range mode.
  GraphLevel flat = TwoRegions(30, 3, 10, 250.0f, 1.0f, SegmentationMode::kRange);
  AddSeedBias({Click(&flat, 2, 1, StrokeLabel::kBackground)}, 0, p, &flat, nullptr);
  EXPECT_GT(flat.seed_fg[1 * 30 + 12], 0.0f);
}

TEST(SeedBias, OffAtRadiusZeroAndAppendedStrokesAddToTheOld) {
  SegmentationParams p;
  p.seed_radius_px = 0.0;
  GraphLevel l = TwoRegions(20, 3, 10, 200.0f, 1.0f, SegmentationMode::kColor);
  std::vector<Stroke> strokes = {Click(&l, 2, 1, StrokeLabel::kForeground)};
  AddSeedBias(strokes, 0, p, &l, nullptr);
  EXPECT_TRUE(l.seed_fg.empty());
  p.seed_radius_px = 6.0;
  AddSeedBias(strokes, 0, p, &l, nullptr);
  const float left = l.seed_bg[1 * 20 + 3];
  EXPECT_GT(left, 0.0f);
  strokes.push_back(Click(&l, 15, 1, StrokeLabel::kBackground));
  std::vector<int> raised;
  AddSeedBias(strokes, 1, p, &l, &raised);  // only the new stroke
  EXPECT_EQ(l.seed_bg[1 * 20 + 3], left);
  EXPECT_GT(l.seed_fg[1 * 20 + 14], 0.0f);
  for (int i : raised) EXPECT_GE(i % 20, 10) << "only the right region rose";
}

}  // namespace
}  // namespace tandem::perception::internal

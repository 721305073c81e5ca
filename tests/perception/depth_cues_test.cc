// Issue 13, item 1: the depth cues for real sensors (support plane, objects crossing the
// rectangle, per-pixel reliability) on a synthetic tabletop whose objects are colored like the
// table, so only depth can tell them apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "perception/graph_cut_segmenter.h"
#include "perception/internal_graph_level.h"
#include "perception/simulated_operator.h"

namespace tandem::perception {
namespace {

constexpr int kW = 320, kH = 240;

struct Region {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
  bool Contains(int u, int v) const { return u >= x0 && u < x1 && v >= y0 && v < y1; }
};

// A table seen from above at a slant: inverse depth linear in the row, 1.5 m at the top row,
// 0.8 m at the bottom one (a plane in the camera frame is linear in (u, v) in 1/z).
double TableDepth(int v) { return 1.0 / (1.0 / 1.5 + (1.0 / 0.8 - 1.0 / 1.5) * v / (kH - 1.0)); }

// Boxes standing on the table: an upright face at the table's depth at its bottom row.
struct Tabletop {
  ImageRgb8 color;
  DepthImage depth;
  Region target, occluder;
};

Tabletop MakeTabletop(bool with_occluder, unsigned seed = 5) {
  Tabletop t{
      ImageRgb8(kW, kH, 3), DepthImage(kW, kH, 1, 0.0f), {130, 80, 190, 150}, {170, 130, 290, 210}};
  std::mt19937 rng(seed);
  std::normal_distribution<double> color_noise(0.0, 6.0), unit(0.0, 1.0);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      double z = TableDepth(v);
      if (t.target.Contains(u, v)) z = TableDepth(t.target.y1 - 1);
      if (with_occluder && t.occluder.Contains(u, v)) z = TableDepth(t.occluder.y1 - 1);
      t.depth.at(u, v) = static_cast<float>(z + internal::DepthSigma(z) * unit(rng));
      // Everything wood-colored: color alone cannot find the objects.
      const int base[3] = {150, 110, 80};
      for (int c = 0; c < 3; ++c) {
        t.color.at(u, v, c) =
            static_cast<uint8_t>(std::clamp(base[c] + color_noise(rng), 0.0, 255.0));
      }
    }
  }
  return t;
}

// IoU against `truth` less `hidden` (scored with the simulated operator's MaskIoU).
double IoU(const Image<uint8_t>& mask, const Region& truth, const Region* hidden = nullptr) {
  Image<uint8_t> t(kW, kH, 1, 0);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u)
      t.at(u, v) = truth.Contains(u, v) && !(hidden && hidden->Contains(u, v)) ? 255 : 0;
  }
  return MaskIoU(mask, t);
}

PixelRect Around(const Region& r, int margin) {
  return {r.x0 - margin, r.y0 - margin, r.x1 - r.x0 + 2 * margin, r.y1 - r.y0 + 2 * margin};
}

TEST(SupportPlane, FindsTheTableUnderTheRectangleNotTheObjectsFace) {
  const Tabletop t = MakeTabletop(false);
  const internal::SupportPlane plane = internal::FitSupportPlane(t.depth, Around(t.target, 8));
  ASSERT_TRUE(plane.valid);
  // On the table the plane is within a millimetre of the truth; on the box it is far behind.
  for (int v : {20, 60, 170, 230}) {
    for (int u : {10, 100, 300}) {
      EXPECT_NEAR(plane.DepthAt(u, v), TableDepth(v), 1e-3) << u << "," << v;
    }
  }
  EXPECT_GT(plane.DepthAt(160, 90) - t.depth.at(160, 90), 0.1);
  // No depth at all: no plane.
  EXPECT_FALSE(internal::FitSupportPlane(DepthImage(kW, kH, 1, 0.0f), {100, 100, 20, 20}).valid);
}

TEST(DepthCues, TheTableCostsObjectTheBoxCostsBackgroundAndHolesCountForNothing) {
  Tabletop t = MakeTabletop(false);
  for (int u = 0; u < 12; ++u) t.depth.at(150 + u, 100) = 0.0f;  // a hole in the box
  t.depth.at(140, 120) = 0.3f;  // a flying pixel far in front of its neighbours
  SegmentationRequest request;
  request.rect = Around(t.target, 8);
  request.mode = SegmentationMode::kColorRange;
  const internal::GraphRegion region = internal::ComputeRegion(t.color, request, 1);
  internal::GraphLevel level;
  internal::BuildLevel(t.color, t.depth, region, request, 1, &level);
  const SegmentationParams params;
  const internal::SupportPlane plane = internal::FitSupportPlane(t.depth, request.rect);
  internal::ComputeDepthCues(plane, {}, params, &level);
  auto at = [&](int u, int v) {
    return static_cast<size_t>(v - level.y0) * level.width + (u - level.x0);
  };
  // A table pixel inside the rectangle (below the box) and a box pixel.
  EXPECT_NEAR(level.support_fg[at(160, 154)], params.support_weight, 0.5);
  EXPECT_EQ(level.support_bg[at(160, 154)], 0.0f);
  EXPECT_NEAR(level.support_bg[at(170, 110)], params.above_support_weight, 0.1);
  EXPECT_EQ(level.support_fg[at(170, 110)], 0.0f);
  EXPECT_EQ(level.depth_weight[at(155, 100)], 0.0f);   // no depth
  EXPECT_LT(level.depth_weight[at(140, 120)], 0.01f);  // mixed / flying pixel
  EXPECT_GT(level.depth_weight[at(170, 120)], 0.5f);
}

TEST(DepthCues, AnObjectInFrontCrossingTheRectangleIsLeftOut) {
  const Tabletop t = MakeTabletop(true);
  SegmentationRequest request;
  request.rect = Around(t.target, 8);
  request.mode = SegmentationMode::kColorRange;
  // The crossing surface is found: the occluder's part inside the rectangle, not the target.
  const internal::SupportPlane plane = internal::FitSupportPlane(t.depth, request.rect);
  const internal::CrossingMap crossing =
      internal::FindCrossingSurfaces(t.depth, plane, request.rect, SegmentationParams{});
  EXPECT_TRUE(crossing.At(180, 140));
  EXPECT_FALSE(crossing.At(150, 100));
  EXPECT_FALSE(crossing.At(100, 200));  // the table is no surface above the support

  // The target's visible part (the occluder hides its lower right corner).
  const Image<uint8_t> mask = SegmentImage(t.color, t.depth, request).mask;
  EXPECT_GT(IoU(mask, t.target, &t.occluder), 0.9);
  // (Without the crossing prior the depth histograms separate this synthetic occluder too;
  // on mOSD's real clutter the prior is what helps: README.md, "Depth on real sensors".)
}

// The occluder leans on the target: its top face recedes from its front edge to the target's
// face without a depth jump, so depth continuity alone joins the two; they meet at a concave
// crease (a valley of inverse depth along the rows).
Tabletop MakeLeaningOccluder() {
  Tabletop t = MakeTabletop(true);
  std::mt19937 rng(9);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double w_target = 1.0 / TableDepth(t.target.y1 - 1);
  const double w_front = 1.0 / TableDepth(t.occluder.y1 - 1);
  constexpr int kTop = 20;  // rows of the occluder's top face
  for (int v = t.occluder.y0; v < t.occluder.y1; ++v) {
    const double f = std::min(1.0, (v - t.occluder.y0) / static_cast<double>(kTop));
    const double z = 1.0 / (w_target + f * (w_front - w_target));
    for (int u = t.occluder.x0; u < t.occluder.x1; ++u)
      t.depth.at(u, v) = static_cast<float>(z + internal::DepthSigma(z) * unit(rng));
  }
  return t;
}

TEST(DepthCues, AnOccluderJoinedToTheTargetInDepthIsSplitAtTheConcaveCrease) {
  const Tabletop t = MakeLeaningOccluder();
  SegmentationRequest request;
  request.rect = Around(t.target, 8);
  request.mode = SegmentationMode::kColorRange;
  const internal::SupportPlane plane = internal::FitSupportPlane(t.depth, request.rect);
  ASSERT_TRUE(plane.valid);
  SegmentationParams no_split;
  no_split.crease_sigmas = 0.0;
  no_split.crossing_outside_fraction = 1.0;
  // Without the split the two are one surface, mostly inside: nothing is crossing.
  const internal::CrossingMap joined =
      internal::FindCrossingSurfaces(t.depth, plane, request.rect, no_split);
  EXPECT_FALSE(joined.At(180, 160));
  EXPECT_FALSE(joined.At(150, 100));
  // Split at the crease, the occluder (front face and top face) crosses, the target does not.
  const internal::CrossingMap split =
      internal::FindCrossingSurfaces(t.depth, plane, request.rect, SegmentationParams{});
  EXPECT_TRUE(split.At(180, 160));
  EXPECT_TRUE(split.At(180, 140));
  EXPECT_FALSE(split.At(150, 100));
  EXPECT_FALSE(split.At(150, 140));
  // And the selection is the target's visible part.
  const double iou = IoU(SegmentImage(t.color, t.depth, request).mask, t.target, &t.occluder);
  EXPECT_GT(iou, 0.9);
  request.mode = SegmentationMode::kRange;
  EXPECT_GT(IoU(SegmentImage(t.color, t.depth, request).mask, t.target, &t.occluder), 0.9);
}

TEST(DepthCues, ATableColoredObjectIsFoundByDepthNotByColor) {
  const Tabletop t = MakeTabletop(false);
  SegmentationRequest request;
  request.rect = Around(t.target, 8);
  request.mode = SegmentationMode::kColorRange;
  EXPECT_GT(IoU(SegmentImage(t.color, t.depth, request).mask, t.target), 0.9);
  request.mode = SegmentationMode::kRange;
  EXPECT_GT(IoU(SegmentImage(t.color, t.depth, request).mask, t.target), 0.9);
  // Color alone sees one wooden surface.
  request.mode = SegmentationMode::kColor;
  EXPECT_LT(IoU(SegmentImage(t.color, t.depth, request).mask, t.target), 0.8);
}

}  // namespace
}  // namespace tandem::perception

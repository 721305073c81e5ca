#include "perception/graph_cut_segmenter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

namespace tandem::perception {
namespace {

struct Box {
  int x0, y0, x1, y1;  // inclusive-exclusive
  bool Contains(int u, int v) const { return u >= x0 && u < x1 && v >= y0 && v < y1; }
};

// Background color `bg` with the boxes painted `fg`, Gaussian noise (sigma 6, seeded).
ImageRgb8 Scene(int w, int h, std::vector<Box> boxes, std::array<int, 3> fg, std::array<int, 3> bg,
                unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 6.0);
  ImageRgb8 img(w, h, 3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      bool in = false;
      for (const Box& b : boxes) in = in || b.Contains(u, v);
      for (int c = 0; c < 3; ++c) {
        img.at(u, v, c) =
            static_cast<uint8_t>(std::clamp((in ? fg : bg)[c] + noise(rng), 0.0, 255.0));
      }
    }
  }
  return img;
}

double IoU(const Image<uint8_t>& mask, const Box& truth) {
  int inter = 0, uni = 0;
  for (int v = 0; v < mask.height(); ++v) {
    for (int u = 0; u < mask.width(); ++u) {
      const bool p = mask.at(u, v) != 0, t = truth.Contains(u, v);
      inter += p && t;
      uni += p || t;
    }
  }
  return uni ? static_cast<double>(inter) / uni : 1.0;
}

const std::array<int, 3> kRed = {200, 40, 40}, kBlue = {40, 60, 200}, kGray = {120, 120, 120};

TEST(GraphCutSegmenter, RectangleAloneFindsTheObject) {
  const Box object{22, 16, 42, 32};
  SegmentationSession s(Scene(64, 48, {object}, kRed, kBlue));
  const SegmentationResult r = s.Segment({{16, 10, 32, 28}, {}, SegmentationMode::kColor});
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  EXPECT_GE(IoU(r.mask, object), 0.97);
  EXPECT_FALSE(r.stats.refined);
  EXPECT_EQ(r.stats.graph_width, 34);  // the rectangle plus a one-pixel ring
  EXPECT_EQ(r.stats.graph_height, 30);
  EXPECT_GE(r.stats.iterations, 1);
  EXPECT_GT(r.stats.energy, 0.0);
}

TEST(GraphCutSegmenter, StrokePixelsNeverFlip) {
  // A blue hole inside the red object (background-colored) and a red object pixel region:
  // a foreground stroke on the hole and a background stroke on the object win.
  const Box object{20, 12, 44, 36};
  ImageRgb8 img = Scene(64, 48, {object}, kRed, kBlue);
  for (int v = 20; v < 28; ++v)
    for (int u = 28; u < 36; ++u)
      for (int c = 0; c < 3; ++c) img.at(u, v, c) = static_cast<uint8_t>(kBlue[c]);
  SegmentationSession s(img);
  SegmentationRequest req{{14, 6, 36, 36}, {}, SegmentationMode::kColor};
  ASSERT_EQ(s.Segment(req).status, SegmentationStatus::kOk);
  req.strokes.push_back({StrokeLabel::kForeground, 2.0, {{30.0, 22.0}, {33.0, 25.0}}});
  req.strokes.push_back({StrokeLabel::kBackground, 1.5, {{23.0, 15.0}}});
  const SegmentationResult r = s.Segment(req);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  EXPECT_TRUE(r.stats.refined);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const double dfg = std::min(std::hypot(u - 30.0, v - 22.0), std::hypot(u - 33.0, v - 25.0));
      if (dfg <= 1.0) {
        EXPECT_EQ(r.mask.at(u, v), 255) << u << "," << v;
      }
      if (std::hypot(u - 23.0, v - 15.0) <= 1.5) {
        EXPECT_EQ(r.mask.at(u, v), 0) << u << "," << v;
      }
    }
  }
  // The same strokes in a fresh session (no refinement) obey them as well.
  const SegmentationResult fresh = SegmentImage(img, {}, req);
  EXPECT_EQ(fresh.mask.at(30, 22), 255);
  EXPECT_EQ(fresh.mask.at(23, 15), 0);
}

// Two touching objects of the same red at 1 m (A) and 2 m (B) in front of a gray wall at
// 3 m; the rectangle holds A and a two-column sliver of B. The boundary weight is low: cutting
// A from B along their same-colored junction costs as much as cutting the sliver from the rest
// of B along the rectangle, and with the default gamma both lose to labelling all background
// (the regional advantage of red over 440 pixels is ~1.5 nats each against 20 rows of
// same-colored edges).
struct TwoObjects {
  Box a{20, 10, 40, 30}, b{40, 10, 60, 30};
  ImageRgb8 color = Scene(80, 40, {a, b}, kRed, kGray);
  DepthImage depth{80, 40, 1, 3.0f};
  SegmentationRequest request{{16, 6, 26, 28}, {}, SegmentationMode::kColor};
  SegmentationParams params;
  TwoObjects() {
    params.smoothness = 5.0;
    params.range_smoothness = 5.0;
    for (int v = 0; v < 40; ++v)
      for (int u = 0; u < 80; ++u) {
        if (a.Contains(u, v)) depth.at(u, v) = 1.0f;
        if (b.Contains(u, v)) depth.at(u, v) = 2.0f;
      }
  }
};

TEST(GraphCutSegmenter, RangeSeparatesObjectsOfTheSameColorThatColorMerges) {
  TwoObjects t;
  const SegmentationResult color = SegmentImage(t.color, t.depth, t.request, t.params);
  ASSERT_EQ(color.status, SegmentationStatus::kOk);
  EXPECT_EQ(color.mask.at(41, 20), 255) << "color alone takes B's sliver with A";
  t.request.mode = SegmentationMode::kRange;
  const SegmentationResult range = SegmentImage(t.color, t.depth, t.request, t.params);
  ASSERT_EQ(range.status, SegmentationStatus::kOk);
  for (int v = 10; v < 30; ++v) {
    EXPECT_EQ(range.mask.at(40, v), 0) << "row " << v;
    EXPECT_EQ(range.mask.at(41, v), 0) << "row " << v;
  }
  EXPECT_GE(IoU(range.mask, t.a), 0.95);
}

TEST(GraphCutSegmenter, PixelsWithoutDepthTakePartThroughTheirColor) {
  TwoObjects t;
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 30; ++u) t.depth.at(u, v) = 0.0f;  // no reading on A's left half
  t.request.mode = SegmentationMode::kColorRange;
  const SegmentationResult r = SegmentImage(t.color, t.depth, t.request, t.params);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  for (int u = 21; u < 30; ++u) EXPECT_EQ(r.mask.at(u, 20), 255) << u;
  EXPECT_EQ(r.mask.at(17, 8), 0);
}

template <typename F>
void ExpectInvalid(F f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(GraphCutSegmenter, BadInputThrowsNamingTheField) {
  SegmentationSession s(Scene(64, 48, {{22, 16, 42, 32}}, kRed, kBlue));
  ExpectInvalid([&] { s.Segment({{50, 10, 20, 10}, {}, SegmentationMode::kColor}); }, "rect");
  ExpectInvalid([&] { s.Segment({{-1, 10, 20, 10}, {}, SegmentationMode::kColor}); }, "rect");
  ExpectInvalid([&] { s.Segment({{10, 10, 0, 10}, {}, SegmentationMode::kColor}); }, "rect");
  ExpectInvalid(
      [&] {
        s.Segment({{10, 10, 20, 20},
                   {{StrokeLabel::kForeground, 3.0, {{5.0, 5.0}, {64.0, 5.0}}}},
                   SegmentationMode::kColor});
      },
      "strokes[0].points_px[1]");
  ExpectInvalid(
      [&] {
        s.Segment({{10, 10, 20, 20},
                   {{StrokeLabel::kBackground, -2.0, {{5.0, 5.0}}}},
                   SegmentationMode::kColor});
      },
      "strokes[0].radius_px");
  ExpectInvalid([&] { s.Segment({{10, 10, 20, 20}, {}, SegmentationMode::kRange}); }, "mode");
  ExpectInvalid([] { SegmentationSession(ImageRgb8(8, 8, 3), DepthImage(8, 7, 1)); }, "depth_m");
  ExpectInvalid([] { SegmentationSession(ImageRgb8(8, 8, 1)); }, "color");
  SegmentationParams p;
  p.smoothness = -1;
  ExpectInvalid([&] { SegmentationSession(ImageRgb8(8, 8, 3), {}, p); }, "params.smoothness");
}

TEST(GraphCutSegmenter, WholeImageRectangleTakesTheFramesBorderAsBackground) {
  const Box object{30, 20, 70, 60};
  SegmentationSession s(Scene(100, 80, {object}, kRed, kBlue));
  const SegmentationResult r = s.Segment({{0, 0, 100, 80}, {}, SegmentationMode::kColor});
  EXPECT_EQ(r.status, SegmentationStatus::kOk);
  EXPECT_GT(IoU(r.mask, object), 0.95);
}

TEST(GraphCutSegmenter, WholeImageRectangleHasNoBackgroundWhenTheBorderIsOff) {
  SegmentationParams params;
  params.frame_border_fraction = 0.0;
  SegmentationSession s(Scene(32, 24, {{8, 8, 20, 16}}, kRed, kBlue), {}, params);
  SegmentationRequest req{{0, 0, 32, 24}, {}, SegmentationMode::kColor};
  const SegmentationResult r = s.Segment(req);
  EXPECT_EQ(r.status, SegmentationStatus::kNoBackground);
  EXPECT_EQ(r.mask.width(), 32);
  // A background stroke gives the models something to learn from.
  req.strokes.push_back({StrokeLabel::kBackground, 2.0, {{2.0, 2.0}, {29.0, 2.0}}});
  EXPECT_EQ(s.Segment(req).status, SegmentationStatus::kOk);
}

TEST(GraphCutSegmenter, CancelledRequestsReturnTheLastMaskAndTheSessionGoesOn) {
  const Box object{22, 16, 42, 32};
  // The brush alone: with its geodesic reach the background click below would claim the
  // whole uniformly red object (as it should), and this test is about cancelling.
  SegmentationParams params;
  params.seed_radius_px = 0.0;
  SegmentationSession s(Scene(64, 48, {object}, kRed, kBlue), {}, params);
  SegmentationRequest req{{16, 10, 32, 28}, {}, SegmentationMode::kColor};
  const CancelToken cancelled = CancelToken::Make();
  cancelled.Cancel();
  EXPECT_EQ(s.Segment(req, cancelled).status, SegmentationStatus::kCancelled);
  const SegmentationResult ok = s.Segment(req);
  ASSERT_EQ(ok.status, SegmentationStatus::kOk);
  req.strokes.push_back({StrokeLabel::kBackground, 2.0, {{30.0, 20.0}}});
  const SegmentationResult stale = s.Segment(req, cancelled);
  EXPECT_EQ(stale.status, SegmentationStatus::kCancelled);
  EXPECT_EQ(stale.mask.vector(), ok.mask.vector());
  const SegmentationResult after = s.Segment(req);
  ASSERT_EQ(after.status, SegmentationStatus::kOk);
  EXPECT_EQ(after.mask.at(30, 20), 0);
}

TEST(GraphCutSegmenter, AStrokeOfACancelledRefinementDoesNotStayWhenTheNextRequestDropsIt) {
  // Refinement paints only appended strokes; a cancelled one's strokes are painted already,
  // so a next request that is not their continuation must be rasterised from scratch.
  const Box object{22, 16, 42, 32};
  SegmentationSession s(Scene(64, 48, {object}, kRed, kBlue));
  SegmentationRequest req{{16, 10, 32, 28}, {}, SegmentationMode::kColor};
  ASSERT_EQ(s.Segment(req).status, SegmentationStatus::kOk);
  SegmentationRequest wrong = req;
  wrong.strokes.push_back({StrokeLabel::kBackground, 3.0, {{30.0, 20.0}}});
  const CancelToken cancelled = CancelToken::Make();
  cancelled.Cancel();
  EXPECT_EQ(s.Segment(wrong, cancelled).status, SegmentationStatus::kCancelled);
  SegmentationRequest other = req;
  other.strokes.push_back({StrokeLabel::kForeground, 2.0, {{36.0, 26.0}}});
  const SegmentationResult r = s.Segment(other);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  EXPECT_EQ(r.mask.at(30, 20), 255) << "the dropped background stroke still holds its pixels";
  EXPECT_EQ(r.mask.at(36, 26), 255);
}

// A red object and a green blob inside the rectangle, on blue (green is found only inside, so
// the rectangle alone takes the blob in); a background click removes it.
struct BlobScene {
  Box object{30, 20, 50, 40}, blob{16, 12, 28, 24};
  ImageRgb8 color;
  SegmentationRequest request{{14, 10, 52, 44}, {}, SegmentationMode::kColor};
  BlobScene() {
    color = Scene(80, 60, {object}, kRed, kBlue);
    for (int v = blob.y0; v < blob.y1; ++v)
      for (int u = blob.x0; u < blob.x1; ++u)
        color.at(u, v, 0) = 40, color.at(u, v, 1) = 200, color.at(u, v, 2) = 40;
  }
};

SegmentationParams Deferred() {
  SegmentationParams p;
  p.defer_refine_model_iterations = true;
  return p;
}

// The blob scene in a session that refines in full (`now`) and one that defers (`later`).
struct NowAndLater {
  BlobScene scene;
  SegmentationSession now{scene.color}, later{scene.color, {}, Deferred()};
  SegmentationRequest req = scene.request;
};

TEST(GraphCutSegmenter, ADeferredRefinementAnswersFirstAndItsPolishIsTheUndeferredMask) {
  NowAndLater t;
  SegmentationSession &now = t.now, &later = t.later;
  SegmentationRequest& req = t.req;
  const SegmentationResult first = now.Segment(req);
  ASSERT_EQ(first.status, SegmentationStatus::kOk);
  ASSERT_EQ(first.mask.at(22, 18), 255) << "the rectangle alone takes the blob in";
  EXPECT_EQ(later.Segment(req).mask.vector(), first.mask.vector());
  EXPECT_FALSE(later.polish_pending()) << "a new rectangle leaves nothing to polish";
  EXPECT_FALSE(later.Polish().has_value());
  req.strokes.push_back({StrokeLabel::kBackground, 2.0, {{22.0, 18.0}}});
  const SegmentationResult full = now.Segment(req);
  const SegmentationResult answer = later.Segment(req);
  ASSERT_EQ(answer.status, SegmentationStatus::kOk);
  EXPECT_EQ(answer.mask.at(22, 18), 0);
  EXPECT_LT(answer.stats.iterations, full.stats.iterations);
  ASSERT_TRUE(later.polish_pending());
  const std::optional<SegmentationResult> polished = later.Polish();
  ASSERT_TRUE(polished.has_value());
  EXPECT_EQ(polished->status, SegmentationStatus::kOk);
  EXPECT_TRUE(polished->stats.refined);
  EXPECT_EQ(polished->mask.vector(), full.mask.vector());
  EXPECT_DOUBLE_EQ(polished->stats.energy, full.stats.energy);
  EXPECT_FALSE(later.polish_pending());
  EXPECT_FALSE(later.Polish().has_value());
}

TEST(GraphCutSegmenter, ANextRequestRunsAPendingPolishFirst) {
  // A caller that never polishes gets the undeferred masks one request late: each refinement
  // runs the previous one's model iterations before its own cut.
  NowAndLater t;
  SegmentationSession &now = t.now, &later = t.later;
  SegmentationRequest& req = t.req;
  SegmentationResult full = now.Segment(req);
  later.Segment(req);
  for (const Stroke& st : {Stroke{StrokeLabel::kBackground, 2.0, {{22.0, 18.0}}},
                           Stroke{StrokeLabel::kForeground, 2.0, {{40.0, 30.0}}},
                           Stroke{StrokeLabel::kBackground, 2.0, {{45.0, 12.0}}}}) {
    req.strokes.push_back(st);
    full = now.Segment(req);
    later.Segment(req);
  }
  const std::optional<SegmentationResult> last = later.Polish();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->mask.vector(), full.mask.vector());
}

}  // namespace
}  // namespace tandem::perception

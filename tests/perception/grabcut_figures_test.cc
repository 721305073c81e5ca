// The README's GrabCut figures (issue 10, item 7): the segmenter with its default parameters
// on the 34 images of ../shared/data/grabcut-msrc, by segmentation_bench's protocol (its
// manifest rectangle, a whole-image one shrunk by 1 px a side; error rate over the rect
// trimap's unknown pixels and IoU with ground truth 128 ignored; NoC: a 5 px disc stroke at
// each perception::ClickSimulator correction, up to 20, 20 when not reached). A change that
// makes the defaults worse than the bounds fails here instead of leaving the README wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "perception/graph_cut_segmenter.h"
#include "perception/simulated_operator.h"

namespace tandem::perception {
namespace {

namespace fs = std::filesystem;

// Measured with the defaults: mean error 7.56 %, NoC@85 1.06, NoC@90 1.88 (issue 13: strokes
// with geodesic reach; 2.26 / 3.41 before). The bounds sit a little above, so a regression of
// a few tenths fails.
constexpr double kMeanErrorPctAtMost = 7.8;
constexpr double kMeanNoc85AtMost = 1.3;
constexpr double kMeanNoc90AtMost = 2.1;
constexpr int kImages = 34;
constexpr int kMaxClicks = 20;
constexpr double kClickRadiusPx = 5.0;

struct Sample {
  std::string name;
  ImageRgb8 color;
  Image<uint8_t> truth, trimap;  // truth: 0 / kTruthIgnore / 255; trimap 128 = unknown
  PixelRect rect;
};

Image<uint8_t> Gray(const fs::path& path) {
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  Image<uint8_t> img(m.cols, m.rows, 1);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) img.at(u, v) = m.at<uint8_t>(v, u);
  return img;
}

// Images through OpenCV as the bench reads them (7 are BMP; JPEG decoders may differ).
ImageRgb8 Color(const fs::path& path) {
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_COLOR);
  ImageRgb8 img(m.cols, m.rows, 3);
  for (int v = 0; v < m.rows; ++v) {
    for (int u = 0; u < m.cols; ++u) {
      const cv::Vec3b& bgr = m.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) img.at(u, v, c) = bgr[2 - c];
    }
  }
  return img;
}

std::vector<Sample> LoadSamples(const fs::path& dir) {
  std::ifstream csv(dir / "manifest.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<Sample> out;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (f.size() < 12) continue;
    Sample s;
    s.name = f[0];
    s.color = Color(dir / "images" / f[1]);
    s.truth = Gray(dir / "gt" / (f[0] + ".png"));
    s.trimap = Gray(dir / "rect" / (f[0] + ".png"));
    const int x0 = std::stoi(f[8]), y0 = std::stoi(f[9]);
    s.rect = {x0, y0, std::stoi(f[10]) - x0 + 1, std::stoi(f[11]) - y0 + 1};
    if (s.rect.width == s.color.width() && s.rect.height == s.color.height())
      s.rect = {1, 1, s.color.width() - 2, s.color.height() - 2};
    out.push_back(std::move(s));
  }
  return out;
}

// % of the trimap's unknown pixels mislabelled, ground truth kTruthIgnore left out.
double ErrorPct(const Image<uint8_t>& mask, const Sample& s) {
  size_t wrong = 0, unknown = 0;
  for (size_t i = 0; i < mask.size(); ++i) {
    const uint8_t t = s.truth.data()[i];
    if (t == kTruthIgnore || s.trimap.data()[i] != 128) continue;
    ++unknown;
    wrong += (mask.data()[i] != 0) != (t == 255);
  }
  return unknown ? 100.0 * static_cast<double>(wrong) / static_cast<double>(unknown) : 0.0;
}

struct Figures {
  double error_pct = 0;
  int noc85 = kMaxClicks, noc90 = kMaxClicks;
};

Figures RunDefaults(const Sample& s) {
  SegmentationSession session(s.color);
  SegmentationRequest req;
  req.rect = s.rect;
  Image<uint8_t> mask = session.Segment(req).mask;
  Figures f;
  f.error_pct = ErrorPct(mask, s);
  double iou = MaskIoU(mask, s.truth);
  if (iou >= 0.85) f.noc85 = 0;
  if (iou >= 0.90) f.noc90 = 0;
  ClickSimulator sim;
  for (int c = 1; c <= kMaxClicks && f.noc90 == kMaxClicks; ++c) {
    const std::optional<Correction> k = sim.Next(mask, s.truth);
    if (!k) break;
    req.strokes.push_back({k->label, kClickRadiusPx, {Eigen::Vector2d(k->u, k->v)}});
    mask = session.Segment(req).mask;
    iou = MaskIoU(mask, s.truth);
    if (iou >= 0.85 && f.noc85 == kMaxClicks) f.noc85 = c;
    if (iou >= 0.90) f.noc90 = c;
  }
  return f;
}

TEST(GrabCutFiguresTest, DefaultsKeepTheReadmeErrorRateAndClicks) {
  const fs::path dir = fs::path(TANDEM_SHARED_DATA_DIR) / "grabcut-msrc";
  ASSERT_TRUE(fs::exists(dir / "manifest.csv")) << dir;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Sample> samples = LoadSamples(dir);
  ASSERT_EQ(static_cast<int>(samples.size()), kImages);
  double error = 0, noc85 = 0, noc90 = 0;
  for (const Sample& s : samples) {
    const Figures f = RunDefaults(s);
    std::printf("%-10s err %6.2f %%  NoC@85 %2d  NoC@90 %2d\n", s.name.c_str(), f.error_pct,
                f.noc85, f.noc90);
    error += f.error_pct, noc85 += f.noc85, noc90 += f.noc90;
  }
  const double n = static_cast<double>(samples.size());
  error /= n, noc85 /= n, noc90 /= n;
  std::printf("mean: err %.2f %%  NoC@85 %.2f  NoC@90 %.2f  (%.1f s)\n", error, noc85, noc90,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_LE(error, kMeanErrorPctAtMost);
  EXPECT_LE(noc85, kMeanNoc85AtMost);
  EXPECT_LE(noc90, kMeanNoc90AtMost);
}

// The deferral tests' images: the manifest's first eight (none when the data is missing).
std::vector<Sample> FirstEight() {
  const fs::path dir = fs::path(TANDEM_SHARED_DATA_DIR) / "grabcut-msrc";
  if (!fs::exists(dir / "manifest.csv")) return {};
  std::vector<Sample> samples = LoadSamples(dir);
  samples.resize(std::min<size_t>(samples.size(), 8));
  return samples;
}

// The page's server answers a refinement before its model iterations and polishes after
// (defer_refine_model_iterations): polished, every click's mask is the undeferred one, bit for
// bit, and on real images the answer before the polish does differ now and then.
TEST(GrabCutFiguresTest, DeferredRefinementsPolishToTheUndeferredMasks) {
  const std::vector<Sample> samples = FirstEight();
  ASSERT_EQ(samples.size(), 8u);
  SegmentationParams deferred;
  deferred.defer_refine_model_iterations = true;
  int clicks = 0, differed = 0;
  for (size_t k = 0; k < 8; ++k) {
    const Sample& s = samples[k];
    SegmentationSession now(s.color), later(s.color, {}, deferred);
    SegmentationRequest req;
    req.rect = s.rect;
    Image<uint8_t> mask = now.Segment(req).mask;
    ASSERT_EQ(later.Segment(req).mask.vector(), mask.vector()) << s.name;
    ClickSimulator sim;
    for (int c = 1; c <= 4; ++c) {
      const std::optional<Correction> next = sim.Next(mask, s.truth);
      if (!next) break;
      req.strokes.push_back({next->label, kClickRadiusPx, {Eigen::Vector2d(next->u, next->v)}});
      mask = now.Segment(req).mask;
      const SegmentationResult answer = later.Segment(req);
      const std::optional<SegmentationResult> polished = later.Polish();
      ASSERT_TRUE(polished.has_value()) << s.name << " click " << c;
      ASSERT_EQ(polished->mask.vector(), mask.vector()) << s.name << " click " << c;
      ++clicks;
      differed += answer.mask.vector() != mask.vector();
    }
  }
  std::printf("%d of %d answers changed by their polish\n", differed, clicks);
  EXPECT_GT(clicks, 10);
  EXPECT_GT(differed, 0);
}

// The page's server also answers a new rectangle from the coarse level and polishes at full
// resolution after (defer_fine_level): polished, the first mask is the undeferred one bit for
// bit; a caller that never polishes gets the same refinements one request later (the next
// Segment() runs the pending level first); the early answer is blocky, so it differs.
TEST(GrabCutFiguresTest, ADeferredFirstMaskPolishesToTheUndeferredOne) {
  const std::vector<Sample> samples = FirstEight();
  ASSERT_EQ(samples.size(), 8u);
  SegmentationParams deferred;
  deferred.defer_refine_model_iterations = true;
  deferred.defer_fine_level = true;
  SegmentationParams refine_deferred;
  refine_deferred.defer_refine_model_iterations = true;
  int coarse = 0, differed = 0;
  for (size_t k = 0; k < 8; ++k) {
    const Sample& s = samples[k];
    SegmentationSession now(s.color, {}, refine_deferred), later(s.color, {}, deferred),
        never(s.color, {}, deferred);
    SegmentationRequest req;
    req.rect = s.rect;
    const SegmentationResult full = now.Segment(req);
    const SegmentationResult answer = later.Segment(req);
    never.Segment(req);
    ASSERT_EQ(answer.status, SegmentationStatus::kOk) << s.name;
    if (!later.polish_pending()) {  // a rectangle small enough for one level: nothing deferred
      EXPECT_EQ(answer.mask.vector(), full.mask.vector()) << s.name;
      continue;
    }
    ++coarse;
    EXPECT_LT(answer.stats.graph_width, full.stats.graph_width) << s.name;
    differed += answer.mask.vector() != full.mask.vector();
    const std::optional<SegmentationResult> polished = later.Polish();
    ASSERT_TRUE(polished.has_value()) << s.name;
    EXPECT_FALSE(polished->stats.refined) << s.name;
    ASSERT_EQ(polished->mask.vector(), full.mask.vector()) << s.name;
    EXPECT_DOUBLE_EQ(polished->stats.energy, full.stats.energy) << s.name;
    EXPECT_FALSE(later.polish_pending()) << s.name;
    // The first click: the same answer whether the first mask was polished or not.
    ClickSimulator sim;
    const std::optional<Correction> next = sim.Next(full.mask, s.truth);
    if (!next) continue;
    req.strokes.push_back({next->label, kClickRadiusPx, {Eigen::Vector2d(next->u, next->v)}});
    const SegmentationResult a = now.Segment(req), b = later.Segment(req), c = never.Segment(req);
    EXPECT_EQ(b.mask.vector(), a.mask.vector()) << s.name;
    EXPECT_EQ(c.mask.vector(), a.mask.vector()) << s.name;
  }
  std::printf("%d of 8 first masks deferred, %d of them changed by their polish\n", coarse,
              differed);
  EXPECT_GE(coarse, 6);
  EXPECT_GT(differed, 0);
}

}  // namespace
}  // namespace tandem::perception

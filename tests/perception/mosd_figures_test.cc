// The README's mOSD figures (issue 13): rectangle-only IoU per cue on the organized Kinect
// clouds of ../shared/data/mosd-tabletop by selection_cues_bench's protocol (each labelled
// object with at least 50 pixels; rectangle = its label box + 8 px; label 0 and pixels without
// depth count as not the object), with the default parameters. A change that makes the
// defaults worse than the bounds fails here instead of leaving the README wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "../test_utilities/shared_data.h"
#include "../test_utilities/truth_masks.h"
#include "perception/graph_cut_segmenter.h"
#include "sensor/internal_pcl.h"

namespace tandem::perception {
namespace {

// Measured with the defaults (2026-12-25): color 0.603, range 0.879, color + range 0.875 over
// 61 objects. The bounds sit a little below, so a regression of about 0.01 fails.
constexpr double kColorRangeAtLeast = 0.865;
constexpr double kRangeAtLeast = 0.865;
constexpr double kColorAtLeast = 0.59;
// Color + range is not above range alone yet (issue 13 asks it to be); it must not fall behind.
constexpr double kColorRangeBelowRangeAtMost = 0.01;
constexpr size_t kObjects = 61;

struct Frame {
  std::string name;
  ImageRgb8 color;
  DepthImage depth;
  std::vector<uint16_t> labels;
};

std::vector<Frame> OrganizedFrames() {
  std::vector<Frame> frames;
  for (const auto& f :
       testing::FilesWithExtension(TANDEM_SHARED_DATA_DIR "/mosd-tabletop", ".pcd")) {
    if (sensor::internal::ReadPcdHeader(f).height <= 1) continue;  // test43: unorganized
    const sensor::internal::PcdFrame pcd = sensor::internal::ReadOrganizedPcd(f);
    if (!pcd.labels) continue;
    Frame frame{f.stem().string(), ImageRgb8(pcd.cloud.width, pcd.cloud.height, 3),
                DepthImage(pcd.cloud.width, pcd.cloud.height, 1, 0.0f), pcd.labels->vector()};
    for (int v = 0; v < pcd.cloud.height; ++v) {
      for (int u = 0; u < pcd.cloud.width; ++u) {
        const auto& p = pcd.cloud.at(u, v);
        frame.color.at(u, v, 0) = p.r, frame.color.at(u, v, 1) = p.g, frame.color.at(u, v, 2) = p.b;
        if (p.valid() && p.z > 0.0f) frame.depth.at(u, v) = p.z;
      }
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

TEST(MosdFiguresTest, RectangleOnlyIouPerCueMatchesTheReadme) {
  const std::vector<Frame> frames = OrganizedFrames();
  ASSERT_EQ(frames.size(), 12u) << "../shared/data/mosd-tabletop: 12 organized clouds expected";
  constexpr SegmentationMode kModes[3] = {SegmentationMode::kColor, SegmentationMode::kRange,
                                          SegmentationMode::kColorRange};
  double sum[3] = {0.0, 0.0, 0.0};
  size_t objects = 0;
  for (const Frame& f : frames) {
    const int w = f.color.width(), h = f.color.height();
    std::vector<int> ids;  // mOSD: label / 10 is the object, 1 the table; >= 2 objects
    for (uint16_t l : f.labels) {
      if (l >= 20 && std::find(ids.begin(), ids.end(), l / 10) == ids.end()) ids.push_back(l / 10);
    }
    std::sort(ids.begin(), ids.end());
    for (int k : ids) {
      std::vector<uint8_t> truth(f.labels.size());
      for (size_t i = 0; i < truth.size(); ++i) truth[i] = f.labels[i] / 10 == k ? 1 : 0;
      if (std::count(truth.begin(), truth.end(), 1) < 50) continue;
      SegmentationRequest request;
      request.rect = testing::TruthBoxPlus(truth, w, h, 8);
      double iou[3];
      for (int m = 0; m < 3; ++m) {
        request.mode = kModes[m];
        SegmentationSession session(f.color, f.depth);
        iou[m] = testing::TruthIou(session.Segment(request).mask, truth);
        sum[m] += iou[m];
      }
      ++objects;
      std::printf("%s/object%d: color %.3f range %.3f c+r %.3f\n", f.name.c_str(), k - 1, iou[0],
                  iou[1], iou[2]);
    }
  }
  ASSERT_EQ(objects, kObjects);
  const double n = static_cast<double>(objects);
  const double color = sum[0] / n, range = sum[1] / n, color_range = sum[2] / n;
  std::printf("MEAN color %.3f range %.3f c+r %.3f\n", color, range, color_range);
  EXPECT_GE(color_range, kColorRangeAtLeast);
  EXPECT_GE(range, kRangeAtLeast);
  EXPECT_GE(color, kColorAtLeast);
  EXPECT_GT(color_range, color + 0.2);
  EXPECT_GE(color_range, range - kColorRangeBelowRangeAtMost);
}

}  // namespace
}  // namespace tandem::perception

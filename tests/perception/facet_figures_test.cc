// The README's facet figures (issue 10, item 7): facets detected with the default parameters
// on the 12 organized mOSD tabletop clouds, scored as facet_bench scores them. mOSD labels:
// 0 none, 1-9 table, 10 k .. 10 k + 9 parts of object k.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../test_utilities/shared_data.h"
#include "perception/facets.h"
#include "sensor/recorded_source.h"

namespace tandem::perception {
namespace {

namespace fs = std::filesystem;

// Measured with facet_bench (issue 10): 26 of the 61 objects have a pure facet covering
// >= 50 % of them (several more hold 44-49 %), mean best coverage 0.475, and all 61 have a
// pure facet of >= 200 px. The bounds sit a little below: losing three objects or 2.5 points
// of mean coverage fails here.
constexpr int kMosdObjects = 61;
constexpr int kStrictAtLeast = 24;
constexpr double kMeanCoverageAtLeast = 0.45;

/** One labelled object: its pixels, and its best facets by the two measures. */
struct ObjectScore {
  std::string scene;
  int object = 0;
  int px = 0;
  double best_coverage = 0;  // share of the object's pixels on one facet lying >= 80 % on it
  double best_purity = 0;    // share of a >= 200 px facet's pixels on the object
};

std::vector<ObjectScore> ScoreScene(const std::string& scene, const FacetSet& set,
                                    const LabelImage& facets, const LabelImage& truth) {
  std::map<int, int> object_px;
  for (uint16_t l : truth.vector())
    if (l >= 10) ++object_px[l / 10];
  std::vector<std::map<int, int>> on(set.facets.size() + 1);  // facet -> object -> px
  for (size_t i = 0; i < facets.size(); ++i)
    if (facets.data()[i]) ++on[facets.data()[i]][truth.data()[i] / 10];
  std::vector<ObjectScore> scores;
  for (const auto& [object, px] : object_px) {
    ObjectScore o{scene, object, px, 0, 0};
    for (const Facet& f : set.facets) {
      const auto it = on[f.id].find(object);
      if (it == on[f.id].end()) continue;
      const double purity = static_cast<double>(it->second) / f.pixel_count;
      if (purity >= 0.8) o.best_coverage = std::max(o.best_coverage, double(it->second) / px);
      if (f.pixel_count >= 200) o.best_purity = std::max(o.best_purity, purity);
    }
    scores.push_back(o);
  }
  return scores;
}

TEST(FacetFiguresTest, MosdObjectsAreCoveredByOneFacetAndByAPureOne) {
  const fs::path dir = fs::path(TANDEM_SHARED_DATA_DIR) / "mosd-tabletop";
  ASSERT_TRUE(fs::exists(dir)) << dir;
  const std::vector<fs::path> files = testing::FilesWithExtension(dir, ".pcd");
  int scenes = 0;
  std::vector<ObjectScore> objects;
  FacetImages images;
  for (const fs::path& file : files) {
    if (file.stem() == "test43") continue;  // stored unorganized (the data's README)
    const Snapshot s = sensor::LoadOrganizedPcd(file);
    ASSERT_TRUE(s.labels) << file;
    const FacetSet set = DetectFacets(s.depth_m, s.intrinsics, s.X_WC, {}, images);
    const auto scored = ScoreScene(file.stem(), set, images.labels, *s.labels);
    objects.insert(objects.end(), scored.begin(), scored.end());
    ++scenes;
  }
  ASSERT_EQ(scenes, 12);
  ASSERT_EQ(static_cast<int>(objects.size()), kMosdObjects);

  int strict = 0;
  double coverage_sum = 0;
  std::string missed;
  for (const ObjectScore& o : objects) {
    // Purity, as the README has said since issue 5: every object.
    EXPECT_GE(o.best_purity, 0.8) << o.scene << " object " << o.object << " (" << o.px << " px)";
    coverage_sum += o.best_coverage;
    if (o.best_coverage >= 0.5) {
      ++strict;
    } else {
      missed += " " + o.scene + "/" + std::to_string(o.object) + " (" +
                std::to_string(static_cast<int>(100 * o.best_coverage)) + " %)";
    }
  }
  EXPECT_GE(strict, kStrictAtLeast) << "objects under 50 %:" << missed;
  EXPECT_GE(coverage_sum / kMosdObjects, kMeanCoverageAtLeast);
}

}  // namespace
}  // namespace tandem::perception

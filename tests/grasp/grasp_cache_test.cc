#include "grasp/grasp_cache.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scene/object_generator.h"

namespace tandem::grasp {
namespace {

std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tandem_grasp_cache_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

void ExpectSame(const std::vector<GraspCandidate>& a, const std::vector<GraspCandidate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].width_m, b[i].width_m);
    EXPECT_EQ(a[i].pregrasp_opening_m, b[i].pregrasp_opening_m);
    EXPECT_EQ(a[i].score, b[i].score);
    EXPECT_EQ(a[i].X_OG.matrix(), b[i].X_OG.matrix());  // bit-exact round trip
  }
}

TEST(GraspCache, GeneratesOnceThenHitsWithTheSameGrasps) {
  const auto dir = FreshDir("hit");
  const scene::TriMesh can = scene::MakeBuiltinObject("soup_can");
  GraspCache cache(dir);
  GraspCacheOutcome outcome{};
  const auto first = cache.Get(can, "soup_can", &outcome);
  EXPECT_EQ(outcome, GraspCacheOutcome::kGenerated);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(std::filesystem::exists(cache.PathFor(can)));
  // A second cache on the same folder (as in a later run) reads the file.
  GraspCache again(dir);
  const auto second = again.Get(can, "soup_can", &outcome);
  EXPECT_EQ(outcome, GraspCacheOutcome::kHit);
  ExpectSame(first, second);
  std::filesystem::remove_all(dir);
}

TEST(GraspCache, KeyFollowsGeometryAndParams) {
  const scene::TriMesh can = scene::MakeBuiltinObject("soup_can");
  scene::TriMesh moved = can;
  moved.positions[0].x() += 1e-6f;
  const GraspParams p;
  GraspParams q;
  q.gripper.max_opening_m = 0.08;
  EXPECT_EQ(GraspKey(can, p), GraspKey(scene::MakeBuiltinObject("soup_can"), p));
  EXPECT_NE(GraspKey(can, p), GraspKey(moved, p));
  EXPECT_NE(GraspKey(can, p), GraspKey(can, q));
}

TEST(GraspCache, DamagedFileIsRegenerated) {
  const auto dir = FreshDir("damaged");
  const scene::TriMesh cup = scene::MakeBuiltinObject("coffee_cup");
  GraspCache cache(dir);
  const auto good = cache.Get(cup);
  {
    std::ofstream(cache.PathFor(cup)) << R"({"format": "tandem-grasps", "version": 1, "key": "0")";
  }
  GraspCacheOutcome outcome{};
  const auto again = cache.Get(cup, "", &outcome);
  EXPECT_EQ(outcome, GraspCacheOutcome::kGenerated);
  ExpectSame(good, again);
  cache.Get(cup, "", &outcome);
  EXPECT_EQ(outcome, GraspCacheOutcome::kHit);
  std::filesystem::remove_all(dir);
}

TEST(GraspCache, ParsingNamesTheProblem) {
  try {
    GraspsFromJson(R"({"format": "tandem-grasps", "version": 2, "key": "00000000000000ff",
                       "grasps": [{"kind": "side"}]})",
                   0xff, "fixture.json");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fixture.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("width_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GraspsFromJson(R"({"format": "tandem-grasps", "version": 2, "key": "1",
                                  "grasps": []})",
                              0xff, "k.json"),
               std::invalid_argument);
}

TEST(GraspCache, NoFolderMeansNoFiles) {
  GraspCache cache{std::filesystem::path{}};
  GraspCacheOutcome outcome{};
  EXPECT_FALSE(cache.Get(scene::MakeBuiltinObject("soup_can"), "", &outcome).empty());
  EXPECT_EQ(outcome, GraspCacheOutcome::kGenerated);
  EXPECT_TRUE(cache.PathFor(scene::MakeBuiltinObject("soup_can")).empty());
}

}  // namespace
}  // namespace tandem::grasp

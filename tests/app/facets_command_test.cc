// `tandem facets` called as main calls it: a real organized Kinect cloud, the images and
// JSON it writes, and the clear errors for an unorganized cloud and bad options.
#include "app/facets_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../test_utilities/temp_dir.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "common/image_io.h"
#include "sensor/recorded_source.h"
#include "sensor/snapshot_io.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
const fs::path kData = TANDEM_SHARED_DATA_DIR;

TEST(FacetsCommandTest, WritesImagesLabelsAndJsonForAnOrganizedCloud) {
  const fs::path out = tandem::testing::UniqueTempDir("facets_command_test_mug");
  const fs::path cloud = kData / "pcl-organized-rgbd" / "table_scene_mug_stereo_textured.pcd";
  ASSERT_EQ(RunFacetsCommand({"--cloud", cloud.string(), "--out", out.string()}), kExitOk);
  for (const char* name :
       {"depth_edges.png", "normals.png", "overlay.png", "mean_shift.png", "facets_color.png"}) {
    const Image<uint8_t> image = DecodePng(ReadFileBytes(out / name));
    EXPECT_EQ(image.width(), 640) << name;
    EXPECT_EQ(image.height(), 480) << name;
  }
  const ImageU16 labels = DecodePng16(ReadFileBytes(out / "facets.png"));
  ASSERT_EQ(labels.width(), 640);
  const auto bytes = ReadFileBytes(out / "facets.json");
  const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end());
  const auto& facets = j.at("facets");
  ASSERT_GT(facets.size(), 1u);
  int max_label = 0;
  for (uint16_t l : labels.vector()) max_label = std::max<int>(max_label, l);
  EXPECT_EQ(max_label, static_cast<int>(facets.size()));
  for (size_t i = 0; i < facets.size(); ++i) {
    const auto& f = facets[i];
    EXPECT_EQ(f.at("id"), static_cast<int>(i + 1));
    EXPECT_GE(f.at("pixel_count").get<int>(), 200);
    EXPECT_EQ(f.at("cog_m").size(), 3u);
    EXPECT_EQ(f.at("extent_m").size(), 3u);
    EXPECT_EQ(f.at("axes").at(2).size(), 3u);
    ASSERT_EQ(f.at("actions").size(), 3u);
    EXPECT_EQ(f.at("actions")[0].at("kind"), "grasp");
  }
  // The table under the mug is the support.
  EXPECT_EQ(j.at("support").at("source"), "ransac");
  EXPECT_TRUE(facets[0].at("is_support").get<bool>());
  EXPECT_GT(j.at("timings_ms").at("total").get<double>(), 0.0);
}

// The facet count in DIR/facets.json, after checking that facets.png has the frame's size.
size_t FacetCount(const fs::path& out) {
  const ImageU16 labels = DecodePng16(ReadFileBytes(out / "facets.png"));
  EXPECT_EQ(labels.width(), 640);
  EXPECT_EQ(labels.height(), 480);
  const auto bytes = ReadFileBytes(out / "facets.json");
  return nlohmann::json::parse(bytes.begin(), bytes.end()).at("facets").size();
}

TEST(FacetsCommandTest, ReadsSnapshotFoldersAndColorDepthIntrinsicsFiles) {
  const fs::path frames = tandem::testing::UniqueTempDir("facets_command_test_frames");
  const Snapshot snap =
      sensor::LoadOrganizedPcd(kData / "pcl-organized-rgbd" / "grabber_sequences" / "pcd" /
                               "frame_20121214T142255.814212.pcd");
  sensor::WriteSnapshotFiles(snap, frames);
  const auto& k = snap.intrinsics;
  WriteFileText(frames / "intrinsics.json", nlohmann::json({{"width", k.width},
                                                            {"height", k.height},
                                                            {"fx_px", k.fx_px},
                                                            {"fy_px", k.fy_px},
                                                            {"cx_px", k.cx_px},
                                                            {"cy_px", k.cy_px}})
                                                .dump());
  const fs::path a = tandem::testing::UniqueTempDir("facets_command_test_snapshot"),
                 b = tandem::testing::UniqueTempDir("facets_command_test_files");
  ASSERT_EQ(RunFacetsCommand({"--snapshot", frames.string(), "--out", a.string()}), kExitOk);
  EXPECT_GT(FacetCount(a), 1u);
  ASSERT_EQ(RunFacetsCommand({"--color", (frames / "color.png").string(), "--depth",
                              (frames / "depth.png").string(), "--intrinsics",
                              (frames / "intrinsics.json").string(), "--out", b.string(),
                              "--normals", "pcl", "--min-facet-px", "500"}),
            kExitOk);
  EXPECT_GT(FacetCount(b), 1u);
}

TEST(FacetsCommandTest, UnorganizedCloudIsAClearError) {
  const fs::path out = tandem::testing::UniqueTempDir("facets_command_test_test43");
  try {
    RunFacetsCommand(
        {"--cloud", (kData / "mosd-tabletop" / "test43.pcd").string(), "--out", out.string()});
    FAIL() << "an unorganized cloud was accepted";
  } catch (const UsageError&) {
    FAIL() << "a bad file is not a usage error";
  } catch (const std::runtime_error& e) {  // main: exit 1 with the message
    EXPECT_NE(std::string(e.what()).find("unorganized"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test43.pcd"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "facets.json"));
}

TEST(FacetsCommandTest, BadOptionsAreUsageErrors) {
  const std::string cloud =
      (kData / "pcl-organized-rgbd" / "table_scene_mug_stereo_textured.pcd").string();
  EXPECT_THROW(RunFacetsCommand({"--cloud", cloud}), UsageError);  // no --out
  EXPECT_THROW(RunFacetsCommand({"--cloud", cloud, "--out", "/tmp/x", "--normals", "sobel"}),
               UsageError);
  EXPECT_THROW(RunFacetsCommand({"--cloud", cloud, "--out", "/tmp/x", "--depth-jump-m", "-1"}),
               UsageError);
  EXPECT_THROW(RunFacetsCommand({"--color", cloud, "--out", "/tmp/x"}), UsageError);  // no depth
  EXPECT_THROW(RunFacetsCommand({"--cloud", cloud, "--out", "/tmp/x", "--rect", "1,1,5,5"}),
               UsageError);  // not an option of facets
}

}  // namespace
}  // namespace tandem::app

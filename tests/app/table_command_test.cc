// `tandem table` (issue 14, paper 002) as a user runs it: a snapshot of the Doro scene gives the
// table's height, eq. (2)'s neck angle, eq. (1)'s strategy, two rows of three and the front
// object that blocks a back one; a recorded mOSD cloud has a table but no height; bad input
// exits 2 or 1 with the field named. And the Doro robot itself loads with the real Jaco and
// renders. The scene file's truth (the table's 0.80 m) is used only to judge.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../test_utilities/temp_dir.h"
#include "common/image_io.h"
#include "perception/table_scene.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = TANDEM_SOURCE_DIR;
const fs::path kData = TANDEM_SHARED_DATA_DIR;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs `tandem args`, stdout and stderr into `log`; returns the exit code.
int Tandem(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(TANDEM_BIN) + " " + args + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

TEST(TableCommand, DoroSnapshotGivesHeightNeckStrategyRowsAndTheBlocker) {
  const fs::path out = tandem::testing::UniqueTempDir("table_cmd_doro");
  ASSERT_EQ(Tandem("snapshot --scene " + (kSource / "scenes/doro_rows.json").string() +
                       " --tilt 0.62 --out " + (out / "snap").string(),
                   out / "snap.txt"),
            0)
      << ReadText(out / "snap.txt");
  ASSERT_EQ(Tandem("table --snapshot " + (out / "snap").string() + " --target 5 --out " +
                       (out / "table").string(),
                   out / "table.txt"),
            0)
      << ReadText(out / "table.txt");
  const nlohmann::json j = nlohmann::json::parse(ReadText(out / "table" / "table.json"));
  ASSERT_TRUE(j.at("table_found").get<bool>());
  const double h = j.at("table_height_m").get<double>();
  EXPECT_NEAR(h, 0.80, 0.01);
  EXPECT_NEAR(j.at("neck_angle_rad").get<double>(),
              perception::NeckAngle(h, perception::NeckAngleParams{}), 1e-9);
  EXPECT_EQ(j.at("strategy"), 2) << "eq. (1): 0.77 <= 0.80 < 0.87";
  EXPECT_GT(j.at("table_inliers").get<int>(), 20000);
  const auto& objects = j.at("objects");
  ASSERT_EQ(objects.size(), 6u);
  int front = 0, back = 0;
  for (const auto& o : objects) {
    (o.at("row") == "front" ? front : back) += 1;
    EXPECT_EQ(o.at("centroid_m").size(), 3u);
    EXPECT_GT(o.at("size_m").at("height").get<double>(), 0.08);
    EXPECT_GE(o.at("points").get<int>(), 1500 / 4) << "the paper's window, in effective points";
  }
  EXPECT_EQ(front, 3);
  EXPECT_EQ(back, 3);
  // Ids run front to back, left to right: 5 is the back middle one, 2 the front middle one.
  EXPECT_EQ(objects[4].at("color"), "orange");
  EXPECT_EQ(objects[1].at("color"), "green");
  EXPECT_EQ(j.at("target"), 5);
  EXPECT_EQ(j.at("blocking"), 2);
  const ImageU16 labels = DecodePng16(ReadFileBytes(out / "table" / "labels.png"));
  EXPECT_EQ(labels.width(), 640);
  EXPECT_TRUE(fs::exists(out / "table" / "objects.png"));
}

TEST(TableCommand, ARecordedCloudHasATableButNoHeight) {
  const fs::path out = tandem::testing::UniqueTempDir("table_cmd_mosd");
  const fs::path cloud = kData / "mosd-tabletop" / "test24.pcd";
  if (!fs::exists(cloud)) GTEST_SKIP() << "no mOSD data";
  ASSERT_EQ(Tandem("table --cloud " + cloud.string() + " --out " + out.string(), out / "log.txt"),
            0)
      << ReadText(out / "log.txt");
  const nlohmann::json j = nlohmann::json::parse(ReadText(out / "table.json"));
  EXPECT_TRUE(j.at("table_found").get<bool>());
  EXPECT_TRUE(j.at("table_height_m").is_null()) << "a recorded frame has no base frame";
  EXPECT_TRUE(j.at("strategy").is_null());
  EXPECT_GT(j.at("camera_above_table_m").get<double>(), 0.3);
  EXPECT_GE(j.at("objects").size(), 2u) << "test24 has two labelled objects";
}

TEST(TableCommand, BadInputExitsWithTheOptionNamed) {
  const fs::path out = tandem::testing::UniqueTempDir("table_cmd_bad");
  EXPECT_EQ(Tandem("table", out / "none.txt"), 2);
  EXPECT_NE(ReadText(out / "none.txt").find("needs depth"), std::string::npos);
  const std::string cloud = (kData / "mosd-tabletop" / "test24.pcd").string();
  EXPECT_EQ(Tandem("table --cloud " + cloud + " --base-frame floor", out / "frame.txt"), 2);
  EXPECT_NE(ReadText(out / "frame.txt").find("--base-frame"), std::string::npos);
  EXPECT_EQ(Tandem("table --cloud " + cloud + " --target 99", out / "target.txt"), 2);
  EXPECT_NE(ReadText(out / "target.txt").find("--target 99"), std::string::npos);
  EXPECT_EQ(Tandem("table --snapshot /nonexistent", out / "missing.txt"), 1);
  EXPECT_NE(ReadText(out / "missing.txt").find("/nonexistent"), std::string::npos);
}

// Issue 14, item 1: the Doro-like robot with the real Kinova Jaco (meshes referenced from
// ../shared/data through package://example-robot-data) loads strictly and renders.
TEST(RobotCommand, DoroLoadsWithTheRealJacoAndRenders) {
  const fs::path out = tandem::testing::UniqueTempDir("doro_robot");
  const std::string args =
      "robot " + (kSource / "robots/doro/urdf/doro.urdf").string() + " --strict --package-path " +
      (kSource / "robots").string() +
      " --package example-robot-data=" + (kData / "robots-example-robot-data").string() +
      " --render " + (out / "doro.png").string() + " --width 320 --height 240";
  ASSERT_EQ(Tandem(args, out / "doro.txt"), 0) << ReadText(out / "doro.txt");
  const std::string listing = ReadText(out / "doro.txt");
  for (const char* name : {"base_theta_joint", "head_pan_joint", "head_tilt_joint",
                           "j2s6s200_joint_1", "j2s6s200_joint_6", "gripper_left_finger_joint",
                           "gripper_tool_frame", "head_camera_optical_frame"}) {
    EXPECT_NE(listing.find(name), std::string::npos) << name;
  }
  EXPECT_EQ(listing.find("warning:"), std::string::npos) << listing;
  const ImageRgb8 img = ReadColorImage(out / "doro.png");
  const uint8_t* bg = img.data();
  int robot_pixels = 0;
  for (int i = 0; i < img.width() * img.height(); ++i) {
    const uint8_t* p = img.data() + 3 * i;
    robot_pixels += (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2])) > 12;
  }
  EXPECT_GT(robot_pixels, img.width() * img.height() / 20);
}

}  // namespace
}  // namespace tandem::app

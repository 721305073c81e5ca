// Table height, objects and rows (issue 14, paper 002) on the Doro scene as its head camera sees
// it with the Kinect noise model, at table heights 0.70-1.00 m, and the pure functions (eqs. (1)
// and (2), colors, rows). The scene's truth (table height, object names) is used only to judge.
#include "perception/table_scene.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>

#include "../test_utilities/doro_view.h"

namespace tandem::perception {
namespace {

struct DoroWorld {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
};

DoroWorld LoadDoro(double table_height_m) {
  DoroWorld w;
  w.scene = testing::WithTableAt(
      scene::LoadSceneFile(std::filesystem::path(TANDEM_SOURCE_DIR) / "scenes/doro_rows.json"),
      table_height_m);
  w.robot = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(w.scene.robot));
  return w;
}

Snapshot See(const DoroWorld& w, double tilt_rad, uint32_t seed) {
  Snapshot s = testing::SeeAtTilt(w.scene, *w.robot, tilt_rad, seed);
  s.id = "snap-1";
  return s;
}

// The scene object (truth) most of an object's pixels show.
std::string TruthName(const Snapshot& s, const TableScene& t, int id) {
  std::map<int, int> votes;
  for (int v = 0; v < t.labels.height(); ++v) {
    for (int u = 0; u < t.labels.width(); ++u) {
      if (t.labels.at(u, v) == id) ++votes[s.labels->at(u, v)];
    }
  }
  int best = 0, n = 0;
  for (const auto& [label, count] : votes) {
    if (count > n) {
      best = label;
      n = count;
    }
  }
  return best > 0 && best < static_cast<int>(s.label_names.size()) ? s.label_names[best] : "";
}

TEST(TableScene, HeightWithinOneCentimetreAtKnownAndRandomHeights) {
  std::vector<double> heights = {0.70, 0.80, 0.90, 1.00};
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> unknown(0.70, 1.00);
  for (int i = 0; i < 3; ++i) heights.push_back(unknown(rng));
  const TableSceneParams params;
  for (const double h : heights) {
    SCOPED_TRACE("table at " + std::to_string(h) + " m");
    const DoroWorld w = LoadDoro(h);
    // The search starts at the head's lowest tilt of the table search (the scene's 0.75 rad).
    const Snapshot s = See(w, 0.75, 11);
    const TableScene t = AnalyseTable(s, /*has_base_frame=*/true, params);
    ASSERT_TRUE(t.table_found) << t.reason;
    ASSERT_TRUE(t.table_height_m.has_value());
    EXPECT_NEAR(*t.table_height_m, h, 0.01);
    EXPECT_GT(t.table_inliers, ScaledPoints(params.plane_min_inliers, 640L * 480L));
    EXPECT_GT(t.plane_W.z(), 0.99) << "a level table";
  }
}

TEST(TableScene, RowsAndTheBlockingObjectAfterTheNeckAngleOfEq2) {
  for (const double h : {0.70, 0.80, 0.90}) {
    SCOPED_TRACE("table at " + std::to_string(h) + " m");
    const DoroWorld w = LoadDoro(h);
    const TableScene first = AnalyseTable(See(w, 0.75, 3), true, {});
    ASSERT_TRUE(first.table_height_m.has_value()) << first.reason;
    const double neck = NeckAngle(*first.table_height_m, NeckAngleParams{});
    const Snapshot s = See(w, neck, 5);
    const TableScene t = AnalyseTable(s, true, {});
    ASSERT_TRUE(t.table_found) << t.reason;
    ASSERT_EQ(t.objects.size(), 6u) << "three short objects in front, three taller behind";
    ASSERT_TRUE(t.row_split_m.has_value());
    std::map<std::string, int> id_of;
    for (const TableObject& o : t.objects) {
      const std::string name = TruthName(s, t, o.id);
      ASSERT_FALSE(name.empty()) << "object " << o.id;
      id_of[name] = o.id;
      EXPECT_EQ(RowName(o.row), name.substr(0, name.find('_'))) << name;
      EXPECT_EQ(o.color, name.substr(name.find('_') + 1, name.rfind('_') - name.find('_') - 1))
          << name << " mean rgb " << o.mean_rgb.transpose();
      EXPECT_GT(o.height_m, 0.08) << name;
      EXPECT_LT(o.width_m, 0.12) << name;
    }
    // Each back object is blocked by the front object in its line of sight (same y).
    const std::map<std::string, std::string> blocker = {{"back_yellow_bottle", "front_red_box"},
                                                        {"back_orange_box", "front_green_bottle"},
                                                        {"back_purple_bottle", "front_blue_box"}};
    for (const auto& [back, front] : blocker) {
      const std::optional<int> b = BlockingObject(t, id_of.at(back));
      ASSERT_TRUE(b.has_value()) << back;
      EXPECT_EQ(*b, id_of.at(front)) << back;
      EXPECT_FALSE(BlockingObject(t, id_of.at(front)).has_value())
          << "front objects are not blocked";
    }
    // Ids run front to back, left to right.
    EXPECT_EQ(id_of.at("front_red_box"), 1);
    EXPECT_EQ(id_of.at("back_purple_bottle"), 6);
  }
}

TEST(TableScene, NoTableIsReportedNotThrown) {
  Snapshot s;
  s.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, 1.0);
  s.color.Resize(64, 48, 3, 128);
  s.depth_m.Resize(64, 48, 1, 0.0f);
  const TableScene t = AnalyseTable(s, true, {});
  EXPECT_FALSE(t.table_found);
  EXPECT_NE(t.reason.find("no horizontal plane"), std::string::npos) << t.reason;
  EXPECT_TRUE(t.objects.empty());
}

TEST(TableScene, InvalidParamsNameTheField) {
  TableSceneParams p;
  p.max_object_points = 10;
  try {
    p.Validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_object_points"), std::string::npos) << e.what();
  }
}

TEST(TableScene, Eq1ChoosesTheStrategyAndEq2InterpolatesTheNeck) {
  EXPECT_EQ(ChooseStrategy(0.70), 1);
  EXPECT_EQ(ChooseStrategy(0.769), 1);
  EXPECT_EQ(ChooseStrategy(0.77), 2);
  EXPECT_EQ(ChooseStrategy(0.869), 2);
  EXPECT_EQ(ChooseStrategy(0.87), 3);
  EXPECT_EQ(ChooseStrategy(0.999), 3);
  EXPECT_EQ(ChooseStrategy(1.003), 3) << "a 1.00 m table measured a little high";
  EXPECT_FALSE(ChooseStrategy(1.02).has_value());
  NeckAngleParams n;
  n.table_min_m = 0.7;
  n.table_max_m = 1.0;
  n.angle_at_min_rad = 0.6;
  n.angle_at_max_rad = 0.3;
  EXPECT_NEAR(NeckAngle(0.7, n), 0.6, 1e-12);
  EXPECT_NEAR(NeckAngle(0.85, n), 0.45, 1e-12);
  EXPECT_NEAR(NeckAngle(1.0, n), 0.3, 1e-12);
  EXPECT_NEAR(NeckAngle(1.3, n), 0.3, 1e-12) << "clamped to the range";
  n.table_max_m = 0.5;
  EXPECT_THROW(NeckAngle(0.8, n), std::invalid_argument);
}

TEST(TableScene, ColorNames) {
  EXPECT_EQ(ColorName({220, 30, 25}), "red");
  EXPECT_EQ(ColorName({40, 170, 50}), "green");
  EXPECT_EQ(ColorName({30, 60, 220}), "blue");
  EXPECT_EQ(ColorName({240, 215, 30}), "yellow");
  EXPECT_EQ(ColorName({240, 128, 20}), "orange");
  EXPECT_EQ(ColorName({140, 50, 190}), "purple");
  EXPECT_EQ(ColorName({240, 240, 238}), "white");
  EXPECT_EQ(ColorName({20, 20, 22}), "black");
  EXPECT_EQ(ColorName({120, 120, 125}), "gray");
  EXPECT_EQ(ColorName({136, 72, 12}), "orange") << "a shaded orange box";
  EXPECT_EQ(ColorName({100, 60, 30}), "brown");
}

}  // namespace
}  // namespace tandem::perception

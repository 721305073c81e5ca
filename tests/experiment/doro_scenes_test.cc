// Paper 002's FSO / FTO / RO scenes (issue 14, item 8) and its perception on them (items 2-5):
// at every table height the robot measures the table, sets eq. (2)'s neck angle, segments the
// objects and puts each in its row with the right front object blocking each back one. The
// object names (truth) are used only to judge.
#include "experiment/doro_scenes.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "../test_utilities/doro_view.h"
#include "experiment/oracle_world.h"
#include "perception/table_scene.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "sensor/head_camera.h"
#include "task/pick_runner.h"

namespace tandem::experiment {
namespace {

namespace tp = tandem::perception;

Snapshot See(const scene::Scene& sc, const scene::RobotModel& robot, double tilt, uint32_t seed) {
  return testing::SeeAtTilt(sc, robot, tilt, seed);
}

// The truth name most of object `id`'s pixels show ("" when none).
std::string TruthName(const Snapshot& s, const tp::TableScene& t, int id) {
  std::map<int, int> votes;
  for (size_t i = 0; i < t.labels.vector().size(); ++i) {
    if (t.labels.vector()[i] == id) ++votes[s.labels->vector()[i]];
  }
  int best = 0, n = 0;
  for (const auto& [label, count] : votes) {
    if (count > n) best = label, n = count;
  }
  return best > 0 && best < static_cast<int>(s.label_names.size()) ? s.label_names[best] : "";
}

std::string Column(const scene::Scene& sc, const std::string& name) {
  for (const auto& o : sc.objects) {
    if (o.name == name) {
      const double y = (sc.table.X_WT.inverse() * o.X_WO.translation()).y();
      return y > 0.1 ? "left" : y < -0.1 ? "right" : "middle";
    }
  }
  return "";
}

TEST(DoroScenes, SixObjectsInTwoRowsOfEachConfiguration) {
  for (const auto c : {RowConfiguration::kFso, RowConfiguration::kFto, RowConfiguration::kRo}) {
    const scene::Scene sc = MakeDoroScene({0.9, c, 3});
    ASSERT_EQ(sc.objects.size(), 6u);
    int front = 0;
    for (const auto& o : sc.objects) {
      front += o.name.rfind("front_", 0) == 0;
      const double top = o.mesh->Bounds().sizes().z();  // the mesh is scaled already
      EXPECT_GT(top, 0.1) << o.name;
      EXPECT_LT(top, 0.23) << o.name;
    }
    EXPECT_EQ(front, 3);
  }
  EXPECT_THROW(MakeDoroScene({1.5, RowConfiguration::kRo, 1}), std::invalid_argument);
}

TEST(DoroScenes, RowsAndBlockersAreRightInEveryConfigurationAndHeight) {
  int back_seen = 0, back_total = 0;
  for (const auto c : {RowConfiguration::kFso, RowConfiguration::kFto, RowConfiguration::kRo}) {
    for (const double h : {0.70, 0.80, 0.90, 1.00}) {
      const std::string where = std::string(ConfigurationName(c)) + " at " + std::to_string(h);
      SCOPED_TRACE(where);
      const scene::Scene sc = MakeDoroScene({h, c, 7});
      const scene::RobotModel robot = scene::LoadPlacedRobot(sc.robot);
      const tp::TableScene first = tp::AnalyseTable(See(sc, robot, 0.75, 1), true, {});
      ASSERT_TRUE(first.table_height_m.has_value()) << first.reason;
      EXPECT_NEAR(*first.table_height_m, h, 0.01);
      const Snapshot s = See(sc, robot, tp::NeckAngle(*first.table_height_m, {}), 2);
      const tp::TableScene t = tp::AnalyseTable(s, true, {});
      ASSERT_TRUE(t.table_found) << t.reason;
      std::map<std::string, int> id_of;
      int front = 0;
      for (const auto& o : t.objects) {
        const std::string name = TruthName(s, t, o.id);
        ASSERT_FALSE(name.empty()) << "object " << o.id;
        EXPECT_EQ(id_of.count(name), 0u) << name << " split in two";
        id_of[name] = o.id;
        EXPECT_EQ(tp::RowName(o.row), name.substr(0, name.find('_'))) << name;
        front += o.row == tp::TableRow::kFront;
      }
      EXPECT_EQ(front, 3) << "the front row is always in view";
      for (const auto& [name, id] : id_of) {
        if (name.rfind("back_", 0) != 0) continue;
        const auto b = tp::BlockingObject(t, id);
        ASSERT_TRUE(b.has_value()) << name;
        std::string blocker;
        for (const auto& [n, i] : id_of) blocker = i == *b ? n : blocker;
        EXPECT_EQ(Column(sc, blocker), Column(sc, name)) << name << " blocked by " << blocker;
        ++back_seen;
      }
      back_total += 3;
    }
  }
  // Tall front objects hide short ones behind them on high tables (the third strategy's case).
  std::printf("back-row objects segmented: %d of %d\n", back_seen, back_total);
  EXPECT_GE(back_seen, back_total / 2);
}

}  // namespace
}  // namespace tandem::experiment

namespace tandem::experiment {
namespace {

// Issue 14, item 1: the pick planner's joints for the Doro's Jaco come from its chain (base_link
// to the tool), and tandem_mm keeps its torso and 7-DOF arm.
TEST(DoroScenes, ThePlannedJointsAreTheChainsOwn) {
  const scene::Scene sc = MakeDoroScene({0.8, RowConfiguration::kFso, 1});
  const scene::RobotModel doro = scene::LoadPlacedRobot(sc.robot);
  const task::PickRunnerParams p = task::PickRunnerParamsFor(doro);
  const std::vector<std::string> jaco = {"j2s6s200_joint_1", "j2s6s200_joint_2",
                                         "j2s6s200_joint_3", "j2s6s200_joint_4",
                                         "j2s6s200_joint_5", "j2s6s200_joint_6"};
  EXPECT_EQ(p.plan.arm_joints, jaco);
  EXPECT_EQ(p.plan.linear_chain_base_link, "base_link") << "no torso";
  EXPECT_EQ(p.base.linear_chain_base_link, "base_link");
  const scene::Scene mm = scene::LoadSceneFile(scene::DefaultScenePath());
  const scene::RobotModel tandem_mm = scene::LoadPlacedRobot(mm.robot);
  EXPECT_EQ(task::PickRunnerParamsFor(tandem_mm).plan.arm_joints.size(), 8u);
  EXPECT_TRUE(task::ChainJoints(doro, "gripper_tool_frame", "base_link").empty())
      << "the base does not hang below the tool";
  // A continuous joint given past pi (Kinova's home says 4.8 rad) starts wrapped into the
  // planners' [-pi, pi].
  scene::RobotPlacement placement = sc.robot;
  placement.joint_positions["j2s6s200_joint_1"] = 4.8;
  const std::vector<double> q = scene::InitialJointPositions(doro, placement);
  const int k = doro.joints()[static_cast<size_t>(*doro.FindJoint("j2s6s200_joint_1"))].q_index;
  EXPECT_NEAR(q[static_cast<size_t>(k)], 4.8 - 2 * M_PI, 1e-12);
}

}  // namespace
}  // namespace tandem::experiment

namespace tandem::experiment {
namespace {

// Issue 14, item 1: the Doro plans and picks like tandem_mm (in physics; planned on the truth,
// the oracle pick: this checks the robot's arm, hand and planning, not its perception).
TEST(DoroScenes, TheDoroPicksAFrontObjectAndPlacesItBack) {
  const scene::Scene sc =
      scene::LoadSceneFile(scene::DefaultScenePath().parent_path() / "doro_rows.json");
  const scene::RobotModel robot = scene::LoadPlacedRobot(sc.robot);
  const std::vector<double> q_home = scene::InitialJointPositions(robot, sc.robot);
  task::PickRunner runner(sc, robot, q_home, task::PickRunnerParamsFor(robot));
  const auto request = OraclePick(runner, "front_green_bottle");
  ASSERT_TRUE(request.has_value());
  const task::PickOutcome out = runner.Run(*request);
  EXPECT_TRUE(out.success()) << out.reason;
  EXPECT_TRUE(out.lifted);
  EXPECT_TRUE(out.placed);
}

}  // namespace
}  // namespace tandem::experiment

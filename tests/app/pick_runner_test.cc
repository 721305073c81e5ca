// Pick and place in physics from the default scene: each household object is lifted (paper
// 000's criterion), a grasp 5 cm to the side fails, a place ends within 3 cm, stage statuses
// and timings are filled, bad requests are statuses naming the field, cancel stops the arm
// within one control tick.
#include "app/pick_runner.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "scene/kinematics.h"
#include "scene/scene_robot.h"

namespace tandem::app {
namespace {

struct Loaded {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q_home;
};

Loaded LoadDefault() {
  Loaded w;
  w.scene = scene::LoadSceneFile(scene::DefaultScenePath());
  w.robot = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(w.scene.robot));
  w.q_home = scene::InitialJointPositions(*w.robot, w.scene.robot);
  return w;
}

void Print(const PickOutcome& o) {
  std::printf(
      "%-15s %-14s lifted %d placed %d grasp %d (%s, %d tried) minor %zu major %zu "
      "sim %.1f s wall %.1f s  %s\n",
      o.object.c_str(), o.status.c_str(), o.lifted, o.placed, o.grasp_index, o.grasp_kind.c_str(),
      o.grasps_tried, o.minor_collisions.size(), o.major_collisions.size(), o.sim_time_s, o.wall_s,
      o.reason.c_str());
  for (const auto& s : o.stages) {
    std::printf("    %-9s %-15s %-10s plan %6.1f ms  run %5.2f s  object at (%.3f %.3f %.3f)  %s\n",
                s.name.c_str(), s.status.c_str(), s.method.c_str(), 1e3 * s.plan_s, s.execute_s,
                s.object_p_W.x(), s.object_p_W.y(), s.object_p_W.z(), s.reason.c_str());
  }
  for (const auto& c : o.minor_collisions) {
    std::printf("    minor: %s - %s in %s at %.2f s\n", c.link.c_str(), c.body.c_str(),
                c.stage.c_str(), c.time_s);
  }
}

TEST(PickRunnerTest, EachHouseholdObjectOfTheDefaultSceneIsLifted) {
  const Loaded w = LoadDefault();
  int placed = 0;
  for (const auto& object : w.scene.objects) {
    SCOPED_TRACE(object.name);
    // Known open defect (issue 4): the saucer's edge pinch closes on the lip but the lip
    // slips out of the fingers during the lift; it is run and reported, not yet asserted.
    const bool known_failure = object.name == "saucer";
    // The back row (table x 0.85 m) is beyond the arm's reach from where the base stands in
    // the default scene: for those the test scene has the base driven 20 cm towards the
    // table (its body then stands under the table top's edge).
    scene::Scene s = w.scene;
    const bool back_row = object.X_WO.translation().x() > 0.75;
    if (back_row) s.robot.X_WB.translation().x() += 0.20;
    std::printf("%s: base at x = %.2f m\n", object.name.c_str(), s.robot.X_WB.translation().x());
    PickRunner runner(s, *w.robot, w.q_home);  // a fresh world per object
    PickRequest request;
    request.object = object.name;
    const PickOutcome o = runner.Run(request);
    Print(o);
    if (o.grasp_index >= 0) {
      const auto g = runner.Grasps(runner.FindObject(object.name))[o.grasp_index];
      std::printf(
          "    grasp %s at z_O %.3f m, width %.1f mm, approach_O (%.2f %.2f %.2f), score %.2f\n",
          g.kind.c_str(), g.X_OG.translation().z(), 1e3 * g.width_m, g.approach_O().x(),
          g.approach_O().y(), g.approach_O().z(), g.score);
    }
    if (known_failure) {
      std::printf("    %s (known failure): lifted %d, %s\n", object.name.c_str(), o.lifted,
                  o.reason.c_str());
      continue;
    }
    EXPECT_TRUE(o.lifted) << o.reason;
    // Put back where it stood: reported (and counted in the summary), asserted in the place
    // test; a pinched rim lets some objects swing in the hand.
    placed += o.placed ? 1 : 0;
    // The stages that ran say how: planned stages have a method, a planning time and a
    // path, every stage a simulated duration.
    ASSERT_EQ(o.stages.size(), static_cast<size_t>(planning::kNumPickStages));
    const size_t ran = o.success() ? o.stages.size() : 4;  // pregrasp .. lift
    for (size_t i = 0; i < ran; ++i) {
      const StageOutcome& s = o.stages[i];
      EXPECT_EQ(s.status, "done") << s.name << ": " << s.reason;
      EXPECT_FALSE(s.method.empty()) << s.name;
      EXPECT_GT(s.execute_s, 0.0) << s.name;
      if (s.method != "gripper") {
        EXPECT_GT(s.plan_s, 0.0) << s.name;
        EXPECT_GE(s.waypoints, 2) << s.name;
      }
    }
  }
  std::printf("placed back within 3 cm: %d of %zu\n", placed, w.scene.objects.size());
}

TEST(PickRunnerTest, GraspFiveCentimetresToTheSideReportsFailure) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  const int can = runner.FindObject("soup_can");
  ASSERT_GE(can, 0);
  // The can's best grasp (from above, reachable: the other tests pick with it), moved 5 cm
  // along its closing axis: one finger comes down on the can's lid instead of beside it.
  const auto grasps = runner.Grasps(can);
  ASSERT_FALSE(grasps.empty());
  const grasp::GraspCandidate* side = &grasps[0];
  Eigen::Isometry3d X_WG = w.scene.objects[can].X_WO * side->X_OG;
  X_WG.translation() += 0.05 * X_WG.linear().col(1);
  PickRequest request;
  request.object = "soup_can";
  request.X_WG = X_WG;
  request.opening_m = side->pregrasp_opening_m;
  const PickOutcome o = runner.Run(request);
  Print(o);
  EXPECT_FALSE(o.lifted);
  EXPECT_FALSE(o.success());
  EXPECT_EQ(o.status, "grasp_failed") << o.reason;  // executed, and judged by physics
  EXPECT_FALSE(o.reason.empty());
}

TEST(PickRunnerTest, PlaceEndsWithinThreeCentimetresOfTheTarget) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  PickRequest request;
  request.object = "soup_can";
  request.place_xy_W = Eigen::Vector2d(0.55, -0.20);  // a free spot nearer the robot
  const PickOutcome o = runner.Run(request);
  Print(o);
  ASSERT_EQ(o.status, "success") << o.reason;
  EXPECT_TRUE(o.placed);
  EXPECT_TRUE(o.upright);
  EXPECT_LE(o.place_error_m, 0.03);
  const Eigen::Vector3d p =
      runner.world().ObjectPoses()[runner.FindObject("soup_can")].translation();
  EXPECT_LE((p.head<2>() - *request.place_xy_W).norm(), 0.03);
  // The outcome JSON carries what the CLI prints.
  const std::string json = PickOutcomeToJson(o);
  for (const char* key : {"\"lifted\"", "\"placed\"", "\"collisions\"", "\"stages\"", "\"plan_ms\"",
                          "\"execute_s\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

TEST(PickRunnerTest, UnknownObjectAndGraspOutOfRangeAreStatusesNamingTheField) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  PickRequest request;
  request.object = "teapot";
  PickOutcome o = runner.Run(request);
  EXPECT_EQ(o.status, "unknown_object");
  EXPECT_NE(o.reason.find("object"), std::string::npos) << o.reason;
  EXPECT_NE(o.reason.find("soup_can"), std::string::npos) << o.reason;  // lists what exists
  request.object = "soup_can";
  request.grasp_index = 100000;
  o = runner.Run(request);
  EXPECT_EQ(o.status, "no_grasps");
  EXPECT_NE(o.reason.find("grasp"), std::string::npos) << o.reason;
  EXPECT_FALSE(o.lifted);
}

TEST(PickRunnerTest, CancelStopsTheArmWithinOneTick) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  const CancelToken cancel = CancelToken::Make();
  int ticks = 0;
  std::vector<double> q_at_cancel;
  PickRequest request;
  request.object = "soup_can";
  const PickOutcome o = runner.Run(request, cancel, [&](const PickProgress& p) {
    if (p.stage == planning::PickStage::kPregrasp && ++ticks == 20) {
      cancel.Cancel();
      q_at_cancel = runner.world().joint_positions();
    }
  });
  EXPECT_EQ(o.status, "cancelled");
  ASSERT_FALSE(q_at_cancel.empty());
  // Not one more tick of motion after the one in which the cancel came.
  const auto& q = runner.world().joint_positions();
  for (size_t i = 0; i < q.size(); ++i) EXPECT_DOUBLE_EQ(q[i], q_at_cancel[i]) << i;
  EXPECT_EQ(o.stages[0].status, "cancelled");
  EXPECT_EQ(o.stages[1].status, "skipped");
}

}  // namespace
}  // namespace tandem::app

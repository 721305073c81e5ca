// Pick and place in physics from the default scene: each household object is lifted (paper
// 000's criterion; the back row after the base drove to it), a grasp 5 cm to the side fails,
// a place ends within 3 cm, stage statuses and timings are filled, bad requests are statuses
// naming the field, cancel stops the arm (and the base) within one control tick, a drive into
// the table stops where it is blocked, and the head looks at what it is told to.
#include "task/pick_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../test_utilities/default_world.h"
#include "app/wire_outcomes.h"
#include "experiment/oracle_world.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "sim/collision_checker.h"
#include "sim/ground_truth.h"

namespace tandem::task {
namespace {

using Loaded = tandem::testing::DefaultWorld;
Loaded LoadDefault() { return Loaded::Load(); }

void Print(const PickOutcome& o) {
  std::printf(
      "%-15s %-14s lifted %d placed %d grasp %d (%s, %d tried) minor %zu major %zu "
      "sim %.1f s wall %.1f s  %s\n",
      o.object.c_str(), task::StatusName(o.status), o.lifted, o.placed, o.grasp_index,
      o.grasp_kind.c_str(), o.grasps_tried, o.minor_collisions.size(), o.major_collisions.size(),
      o.sim_time_s, o.wall_s, o.reason.c_str());
  for (const auto& s : o.stages) {
    std::printf("    %-9s %-15s %-10s plan %6.1f ms  run %5.2f s  object at (%.3f %.3f %.3f)  %s\n",
                s.name.c_str(), task::StatusName(s.status), s.method.c_str(), 1e3 * s.plan_s,
                s.execute_s, s.object_p_W.x(), s.object_p_W.y(), s.object_p_W.z(),
                s.reason.c_str());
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
    // The back row (table x 0.85 m) is beyond the arm's reach from where the base stands in
    // the default scene: the pick drives the base to it first; the front row is reached from
    // where it stands.
    const bool back_row = object.X_WO.translation().x() > 0.75;
    PickRunner runner(w.scene, *w.robot, w.q_home);  // a fresh world per object
    PickRequest request;
    request.perceived_object = experiment::OraclePick(runner, object.name).value().perceived_object;
    request.drive_if_needed = true;
    const PickOutcome o = runner.Run(request);
    Print(o);
    if (o.drive) {
      std::printf(
          "    drive %s to (%.3f %.3f %.3f), %d grasps reachable, plan %.0f ms, %.2f s  %s\n",
          task::StatusName(o.drive->status), o.drive->base.x_m, o.drive->base.y_m,
          o.drive->base.theta_rad, o.drive->grasps_reachable, 1e3 * o.drive->plan_s,
          o.drive->sim_time_s, o.drive->reason.c_str());
    }
    // The back row must drive; the front row is picked from where the base stands (the pick
    // drives only when none of its grasps plans from here).
    EXPECT_EQ(o.drove, back_row);
    if (back_row) {
      EXPECT_TRUE(o.drove);
      ASSERT_TRUE(o.drive.has_value());
      EXPECT_EQ(o.drive->status, task::DriveStatus::kDone) << o.drive->reason;
      EXPECT_GT(o.base.x_m, 0.02);  // nearer the table than it started
      EXPECT_TRUE(o.drive->contacts.empty());
      // The base stands where the outcome says, and the pick's home stage left it there.
      const auto q = runner.world().joint_positions();
      EXPECT_DOUBLE_EQ(q[w.robot->joints()[*w.robot->FindJoint("base_x_joint")].q_index],
                       o.base.x_m);
    }
    if (o.grasp_index >= 0) {
      const auto g = experiment::OracleGrasps(
          runner, experiment::OracleObjectIndex(runner, object.name))[o.grasp_index];
      std::printf(
          "    grasp %s at z_O %.3f m, width %.1f mm, approach_O (%.2f %.2f %.2f), score %.2f\n",
          g.kind.c_str(), g.X_OG.translation().z(), 1e3 * g.width_m, g.approach_O().x(),
          g.approach_O().y(), g.approach_O().z(), g.score);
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
      EXPECT_EQ(s.status, task::StageStatus::kDone) << s.name << ": " << s.reason;
      EXPECT_FALSE(s.method.empty()) << s.name;
      EXPECT_GT(s.execute_s, 0.0) << s.name;
      if (s.method != "gripper") {
        EXPECT_GT(s.plan_s, 0.0) << s.name;
        EXPECT_GE(s.waypoints, 2) << s.name;
      }
    }
    // A pick that did not succeed says at which stage (issue 10, item 2): never every stage
    // "done" beside a failed status; a failed place is marked on the release or the lowering.
    if (!o.success()) {
      const bool marked = std::any_of(o.stages.begin(), o.stages.end(), [](const StageOutcome& s) {
        return s.status != task::StageStatus::kDone && s.status != task::StageStatus::kSkipped;
      });
      EXPECT_TRUE(marked) << object.name << ": " << o.status << " with every stage done";
    }
    if (o.status == task::PickStatus::kPlaceFailed) {
      const auto& release = o.stages[static_cast<size_t>(planning::PickStage::kRelease)];
      const auto& lower = o.stages[static_cast<size_t>(planning::PickStage::kLower)];
      EXPECT_TRUE(release.status == task::StageStatus::kPlaceFailed ||
                  lower.status == task::StageStatus::kPlaceFailed)
          << o.reason;
    }
  }
  std::printf("placed back within 3 cm: %d of %zu\n", placed, w.scene.objects.size());
}

// A joint's position in q (model order).
double Joint(const Loaded& w, const std::vector<double>& q, const char* name) {
  return q[w.robot->joints()[*w.robot->FindJoint(name)].q_index];
}

TEST(PickRunnerTest, DriveIntoTheTableIsBlockedAndLeavesTheRobotWhereItStopped) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  // The table known from the truth (the oracle): the drive's checks are the planning world's.
  runner.SetPlanningWorld(experiment::OraclePlanningWorld(runner));
  DriveRequest request;
  request.base = planning::BasePose{0.9, 0.0, 0.0};  // the base origin under the table's middle
  int ticks = 0;
  const DriveOutcome d = runner.Drive(request, {}, [&](const PickProgress& p) {
    EXPECT_EQ(p.label, "drive");
    ++ticks;
  });
  std::printf("drive %s at (%.3f %.3f %.3f) after %.2f s, %d ticks: %s\n",
              task::StatusName(d.status), d.base.x_m, d.base.y_m, d.base.theta_rad, d.sim_time_s,
              ticks, d.reason.c_str());
  EXPECT_EQ(d.status, task::DriveStatus::kBlocked);
  EXPECT_NE(d.reason.find("table"), std::string::npos) << d.reason;  // names what it hit
  EXPECT_GT(ticks, 10);
  // It drove towards the table and stopped short of it.
  EXPECT_GT(d.base.x_m, 0.05);
  EXPECT_LT(d.base.x_m, 0.9);
  EXPECT_GT(d.distance_m, 0.05);
  // Consistent: the physics state is where the outcome says, the robot free of the table and
  // the objects (checked where physics holds them), and nothing touched.
  const auto& q = runner.world().joint_positions();
  EXPECT_DOUBLE_EQ(Joint(w, q, "base_x_joint"), d.base.x_m);
  EXPECT_DOUBLE_EQ(Joint(w, q, "base_y_joint"), 0.0);
  EXPECT_DOUBLE_EQ(runner.base_pose().x_m, d.base.x_m);
  scene::Scene now = w.scene;
  runner.world().ApplyToScene(now);
  sim::CollisionChecker checker(now, *w.robot, {w.q_home});
  EXPECT_FALSE(checker.InCollision(q, 0.01));
  EXPECT_TRUE(d.contacts.empty());
  // The next drive starts from there: back where it came from.
  request.base = planning::BasePose{0.0, 0.0, 0.0};
  const DriveOutcome back = runner.Drive(request);
  EXPECT_EQ(back.status, task::DriveStatus::kDone) << back.reason;
  EXPECT_NEAR(back.distance_m, d.base.x_m, 1e-9);
  EXPECT_DOUBLE_EQ(Joint(w, runner.world().joint_positions(), "base_x_joint"), 0.0);
  const std::string json = app::DriveOutcomeJson(back).dump(2);
  EXPECT_NE(json.find("\"theta_rad\""), std::string::npos) << json;
}

TEST(PickRunnerTest, CancelStopsTheBaseWithinOneTickAndTheNextDriveGoesOn) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  const CancelToken cancel = CancelToken::Make();
  DriveRequest request;
  request.reach_perceived = experiment::OraclePick(runner, "wood_bowl").value().perceived_object;
  std::vector<double> q_at_cancel;
  int ticks = 0;
  const DriveOutcome d = runner.Drive(request, cancel, [&](const PickProgress& p) {
    if (p.label == "drive" && ++ticks == 20) {
      cancel.Cancel();
      q_at_cancel = runner.world().joint_positions();
    }
  });
  EXPECT_EQ(d.status, task::DriveStatus::kCancelled) << d.reason;
  ASSERT_FALSE(q_at_cancel.empty());
  const auto& q = runner.world().joint_positions();
  for (size_t i = 0; i < q.size(); ++i) EXPECT_DOUBLE_EQ(q[i], q_at_cancel[i]) << i;
  EXPECT_NEAR(d.base.x_m, Joint(w, q, "base_x_joint"), 1e-12);
  EXPECT_GT(d.distance_m, 0.0);
  // Re-entrant: the same request, uncancelled, gets there from where the base stopped.
  const DriveOutcome again = runner.Drive(request);
  EXPECT_EQ(again.status, task::DriveStatus::kDone) << again.reason;
  EXPECT_GE(again.grasps_reachable, 1);
  EXPECT_NEAR(again.base.x_m, again.target.x_m, 1e-9);
  EXPECT_NEAR(again.base.y_m, again.target.y_m, 1e-9);
}

TEST(PickRunnerTest, HeadLooksAtAnObjectInPhysics) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  const int bowl = experiment::OracleObjectIndex(runner, "white_bowl");
  const Eigen::Vector3d p_W = sim::TrueObjectPoses(runner.world())[bowl].translation();
  int ticks = 0;
  const HeadOutcome h = runner.PointHead(p_W, {}, [&](const PickProgress& p) {
    EXPECT_EQ(p.label, "head");
    ++ticks;
  });
  ASSERT_EQ(h.status, task::HeadStatus::kDone) << h.reason;
  EXPECT_GT(ticks, 1);
  EXPECT_GT(h.sim_time_s, 0.0);
  // The camera's optical axis (+z) passes through the bowl, as physics now holds the head.
  const auto& q = runner.world().joint_positions();
  EXPECT_DOUBLE_EQ(Joint(w, q, "head_pan_joint"), h.pan_rad);
  const Eigen::Isometry3d X_WC =
      scene::LinkPose(*w.robot, q, w.scene.robot.camera_frame, w.scene.robot.X_WB);
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  EXPECT_GT(p_C.z(), 0.3);
  EXPECT_LT(std::hypot(p_C.x(), p_C.y()) / p_C.z(), 2e-3);
  EXPECT_GT(h.pan_rad, 0.1);  // the bowl stands to the left (y 0.30 m)
  EXPECT_EQ(runner.PointHead({NAN, 0, 0}).status, task::HeadStatus::kInvalidRequest);
}

TEST(PickRunnerTest, BadDriveRequestsAndNoDriveAreStatuses) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  DriveRequest both;
  both.base = planning::BasePose{0.1, 0, 0};
  both.reach_perceived = 0;
  EXPECT_EQ(runner.Drive(both).status, task::DriveStatus::kInvalidRequest);
  EXPECT_EQ(runner.Drive(DriveRequest{}).status, task::DriveStatus::kInvalidRequest);
  DriveRequest nan;
  nan.base = planning::BasePose{NAN, 0, 0};
  const DriveOutcome n = runner.Drive(nan);
  EXPECT_EQ(n.status, task::DriveStatus::kInvalidRequest);
  EXPECT_NE(n.reason.find("x_m"), std::string::npos) << n.reason;
  DriveRequest teapot;
  teapot.reach_perceived = 4711;
  const DriveOutcome t = runner.Drive(teapot);
  EXPECT_EQ(t.status, task::DriveStatus::kUnknownObject);
  EXPECT_NE(t.reason.find("reach_perceived"), std::string::npos) << t.reason;
  EXPECT_DOUBLE_EQ(runner.base_pose().x_m, 0.0);
}

TEST(PickRunnerTest, GraspFiveCentimetresToTheSideReportsFailure) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  const int can = experiment::OracleObjectIndex(runner, "soup_can");
  ASSERT_GE(can, 0);
  // The can's best grasp (from above, reachable: the other tests pick with it), moved 5 cm
  // along its closing axis: one finger comes down on the can's lid instead of beside it.
  const auto grasps = experiment::OracleGrasps(runner, can);
  ASSERT_FALSE(grasps.empty());
  const grasp::GraspCandidate* side = &grasps[0];
  Eigen::Isometry3d X_WG = w.scene.objects[can].X_WO * side->X_OG;
  X_WG.translation() += 0.05 * X_WG.linear().col(1);
  PickRequest request;
  request.perceived_object = experiment::OraclePick(runner, "soup_can").value().perceived_object;
  request.X_WG = X_WG;
  request.opening_m = side->pregrasp_opening_m;
  const PickOutcome o = runner.Run(request);
  Print(o);
  EXPECT_FALSE(o.lifted);
  EXPECT_FALSE(o.success());
  EXPECT_EQ(o.status, task::PickStatus::kGraspFailed)
      << o.reason;  // executed, and judged by physics
  EXPECT_FALSE(o.reason.empty());
}

TEST(PickRunnerTest, PlaceEndsWithinThreeCentimetresOfTheTarget) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  PickRequest request;
  request.perceived_object = experiment::OraclePick(runner, "soup_can").value().perceived_object;
  request.place_xy_W = Eigen::Vector2d(0.55, -0.20);  // a free spot nearer the robot
  const PickOutcome o = runner.Run(request);
  Print(o);
  ASSERT_EQ(o.status, task::PickStatus::kSuccess) << o.reason;
  EXPECT_TRUE(o.placed);
  EXPECT_TRUE(o.upright);
  EXPECT_LE(o.place_error_m, 0.03);
  const Eigen::Vector3d p =
      sim::TrueObjectPoses(runner.world())[experiment::OracleObjectIndex(runner, "soup_can")]
          .translation();
  EXPECT_LE((p.head<2>() - *request.place_xy_W).norm(), 0.03);
  // The outcome JSON carries what the CLI prints.
  const std::string json = app::PickOutcomeJson(o).dump(2);
  for (const char* key : {"\"lifted\"", "\"placed\"", "\"collisions\"", "\"stages\"", "\"plan_ms\"",
                          "\"execute_s\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

TEST(PickRunnerTest, UnknownObjectAndGraspOutOfRangeAreStatusesNamingTheField) {
  const Loaded w = LoadDefault();
  PickRunner runner(w.scene, *w.robot, w.q_home);
  PickRequest request;  // no object at all
  PickOutcome o = runner.Run(request);
  EXPECT_EQ(o.status, task::PickStatus::kUnknownObject);
  EXPECT_NE(o.reason.find("perceived_object"), std::string::npos) << o.reason;
  request.perceived_object = 4711;  // not in the planning world
  o = runner.Run(request);
  EXPECT_EQ(o.status, task::PickStatus::kUnknownObject);
  EXPECT_NE(o.reason.find("perceived_object: no object 4711"), std::string::npos) << o.reason;
  EXPECT_FALSE(experiment::OraclePick(runner, "teapot").has_value());
  request.perceived_object = experiment::OraclePick(runner, "soup_can").value().perceived_object;
  request.grasp_index = 100000;
  o = runner.Run(request);
  EXPECT_EQ(o.status, task::PickStatus::kNoGrasps);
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
  request.perceived_object = experiment::OraclePick(runner, "soup_can").value().perceived_object;
  const PickOutcome o = runner.Run(request, cancel, [&](const PickProgress& p) {
    if (p.stage == planning::PickStage::kPregrasp && ++ticks == 20) {
      cancel.Cancel();
      q_at_cancel = runner.world().joint_positions();
    }
  });
  EXPECT_EQ(o.status, task::PickStatus::kCancelled);
  ASSERT_FALSE(q_at_cancel.empty());
  // Not one more tick of motion after the one in which the cancel came.
  const auto& q = runner.world().joint_positions();
  for (size_t i = 0; i < q.size(); ++i) EXPECT_DOUBLE_EQ(q[i], q_at_cancel[i]) << i;
  EXPECT_EQ(o.stages[0].status, task::StageStatus::kCancelled);
  EXPECT_EQ(o.stages[1].status, task::StageStatus::kSkipped);
}

}  // namespace
}  // namespace tandem::task

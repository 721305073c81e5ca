// Picks that plan only on what the robot perceived (issue 12, items 3 and 6): the world model
// is built from the robot's own camera frame (support plane, the operator's fit, the rest as
// occupied voxels), the pick plans against it alone, and physics judges the outcome. A post that
// the camera sees but physics does not have ("physical": false) stands in the pick's way: the
// pick goes around it. The same post invisible to the camera ("visible": false) is not known
// to the robot: it runs into it and the judge reports the collision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../test_utilities/arm_world.h"
#include "../test_utilities/default_world.h"
#include "grasp/object_database.h"
#include "perception/object_fitter.h"
#include "perception/world_model.h"
#include "render/render_thread.h"
#include "scene/body_boxes.h"
#include "sensor/head_camera.h"
#include "sim/collision_checker.h"
#include "sim/ground_truth.h"
#include "task/pick_runner.h"
#include "task/planning_world.h"

namespace tandem::task {
namespace {

using testing::Box;
using testing::TableTop;

constexpr double kPostHeight = 0.30;

/** The soup can alone on the arm's table; with a post at post_xy when given. */
scene::Scene CanScene(const testing::ArmWorld& w, const Eigen::Vector2d* post_xy, bool visible,
                      bool physical) {
  scene::SceneObject can;
  for (const auto& o : w.scene.objects) {
    if (o.name == "soup_can") can = o;
  }
  scene::Scene s = testing::Alone(w.scene, can, 0.60, 0.22, 0.0);
  if (post_xy) {
    scene::SceneObject post = Box({0.05f, 0.05f, static_cast<float>(kPostHeight)}, 0.4);
    post.name = "post";
    post.visible = visible;
    post.physical = physical;
    post.X_WO = Eigen::Translation3d(post_xy->x(), post_xy->y(), TableTop(w.scene)) *
                Eigen::Isometry3d::Identity();
    post.label = 2;
    s.objects.push_back(post);
  }
  return s;
}

struct Perceived {
  PlanningWorld world;
  int can_id = -1;
  int occupied = 0;
};

/**
 * What the robot perceives of `runner`'s world: one frame of its camera into a world model
 * (self-filtered at the measured joints), and the can fitted to the operator's selection (the
 * can's pixels: the simulated operator sees, as a human would).
 */
Perceived Perceive(PickRunner& runner, const scene::RobotModel& robot,
                   const grasp::ObjectDatabase& db, render::RenderThread& render) {
  runner.Settle();
  const scene::Scene& s = runner.scene();
  const sensor::HeadCamera camera(s, robot, render, sensor::RgbdCameraParams::Kinect());
  const std::vector<double> q = runner.world().joint_positions();
  Snapshot snap = camera.Capture(q, sim::TrueObjectPoses(runner.world()), true, 5);
  snap.id = "snap-1";
  perception::WorldModel model;
  const auto up = model.Update(snap, scene::RobotBodyBoxes(robot, q, s.robot.X_WB, 0.03));
  EXPECT_TRUE(up.support_found);
  Image<uint8_t> mask(snap.color.width(), snap.color.height(), 1, 0);
  for (size_t i = 0; i < mask.vector().size(); ++i) {
    if (snap.labels->vector()[i] == 1) mask.vector()[i] = 255;
  }
  const perception::ObjectFit fit = perception::FitObject(snap, mask, db.point_models());
  EXPECT_EQ(fit.status, perception::ObjectFitStatus::kOk) << fit.message;
  Perceived p;
  if (fit.model_index >= 0) {
    p.can_id = model.AddObject(
        PerceivedFit(db.models()[fit.model_index], fit.best.X_WO, fit.best.fitness, snap.id));
  }
  p.world = PlanningWorldFrom(model, db, s.robot);
  p.occupied = static_cast<int>(p.world.voxels_W.size());
  return p;
}

/** A checker of the post alone (no table, no floor): does the robot at q touch it? */
struct PostChecker {
  PostChecker(const scene::Scene& with_post, const scene::RobotModel& robot,
              const std::vector<double>& q_home) {
    scene::Scene only = with_post;
    only.objects = {with_post.objects.back()};
    sim::CollisionCheckerParams p;
    p.include_floor = false;
    p.include_table = false;
    checker = std::make_unique<sim::CollisionChecker>(only, robot,
                                                      std::vector<std::vector<double>>{q_home}, p);
  }
  std::unique_ptr<sim::CollisionChecker> checker;
};

grasp::ObjectDatabase CanDatabase(const testing::ArmWorld& w) {
  scene::Scene models = CanScene(w, nullptr, true, true);
  return grasp::ObjectDatabase::FromScene(models);
}

/** Where the pick that does not know of any post moves its tool: a point to plant one at. */
Eigen::Vector2d PostOnTheBlindPath(const testing::ArmWorld& w, const grasp::ObjectDatabase& db,
                                   render::RenderThread& render) {
  PickRunner runner(CanScene(w, nullptr, true, true), *w.robot, w.q_home,
                    PickRunnerParamsFor(*w.robot));
  Perceived p = Perceive(runner, *w.robot, db, render);
  runner.SetPlanningWorld(p.world);
  PickRequest r;
  r.perceived_object = p.can_id;
  const PickPreview pv = runner.Preview(r);
  EXPECT_TRUE(pv.ok()) << pv.reason;

  const Eigen::Vector3d can(0.60, 0.22, TableTop(w.scene));
  // The first tool point of the way there 20..40 cm from the can (the arm must still reach the
  // can past the post), low enough for the post, and off the strip of the table that the arm
  // at home hides from the camera.
  for (const auto& t : pv.tool_path_W) {
    const double d = (t - can).head<2>().norm();
    if (d > 0.20 && d < 0.40 && std::abs(t.y()) > 0.08 &&
        t.z() < TableTop(w.scene) + kPostHeight - 0.05) {
      return t.head<2>();
    }
  }
  ADD_FAILURE() << "the blind pick's tool path passes nowhere a post could stand";
  return {0.5, 0.0};
}

TEST(PerceivedPick, GoesAroundAPostThePhysicsDoesNotHaveButTheCameraSees) {
  const auto w = testing::LoadArm();
  render::RenderThread render(render::RendererParams{});
  const grasp::ObjectDatabase db = CanDatabase(w);
  const Eigen::Vector2d post_xy = PostOnTheBlindPath(w, db, render);
  const scene::Scene s = CanScene(w, &post_xy, /*visible=*/true, /*physical=*/false);
  std::printf("post at (%.3f, %.3f)\n", post_xy.x(), post_xy.y());
  PickRunner runner(s, *w.robot, w.q_home, PickRunnerParamsFor(*w.robot));
  const Perceived p = Perceive(runner, *w.robot, db, render);
  ASSERT_GE(p.can_id, 0);
  // The post is nobody's fit: occupancy.
  EXPECT_GT(p.occupied, 50) << "the post did not reach the occupancy";
  runner.SetPlanningWorld(p.world);
  PostChecker post(s, *w.robot, w.q_home);
  int ticks = 0, touching = 0;
  PickRequest r;
  r.perceived_object = p.can_id;
  const PickOutcome o = runner.Run(r, {}, [&](const PickProgress&) {
    ++ticks;
    if (post.checker->InCollision(runner.world().joint_positions(), 0.0)) ++touching;
  });
  std::printf("%s: %s, grasp %d (%s), %d ticks, %d touching the post\n", o.object.c_str(),
              StatusName(o.status), o.grasp_index, o.grasp_kind.c_str(), ticks, touching);
  EXPECT_TRUE(o.success()) << o.reason;
  EXPECT_TRUE(o.lifted);
  EXPECT_EQ(o.object, "soup_can") << "the judge names the object the fit stood for";
  EXPECT_GT(ticks, 100);
  EXPECT_EQ(touching, 0) << "the arm passed through the post it saw";
}

TEST(PerceivedPick, DoesNotKnowOfAPostTheCameraCannotSeeAndTheJudgeReportsTheCollision) {
  const auto w = testing::LoadArm();
  render::RenderThread render(render::RendererParams{});
  const grasp::ObjectDatabase db = CanDatabase(w);
  const Eigen::Vector2d post_xy = PostOnTheBlindPath(w, db, render);
  const scene::Scene s = CanScene(w, &post_xy, /*visible=*/false, /*physical=*/true);
  PickRunner runner(s, *w.robot, w.q_home, PickRunnerParamsFor(*w.robot));
  const Perceived p = Perceive(runner, *w.robot, db, render);
  ASSERT_GE(p.can_id, 0);
  runner.SetPlanningWorld(p.world);
  PickRequest r;
  r.perceived_object = p.can_id;
  const PickOutcome o = runner.Run(r);
  const bool hit_minor = std::any_of(o.minor_collisions.begin(), o.minor_collisions.end(),
                                     [](const MinorCollision& c) { return c.body == "post"; });
  const bool hit_major = std::find(o.major_collisions.begin(), o.major_collisions.end(), "post") !=
                         o.major_collisions.end();
  std::printf("%s: %s; post touched %d, toppled %d\n", o.object.c_str(), StatusName(o.status),
              hit_minor, hit_major);
  for (const auto& c : o.minor_collisions) {
    std::printf("  minor: %s - %s in %s\n", c.link.c_str(), c.body.c_str(), c.stage.c_str());
  }
  EXPECT_TRUE(hit_minor || hit_major) << "the robot cannot have avoided a post it never saw";
}

// Issue 12, item 2: the head looks where the arm will move before it moves when the world
// model has not seen that region. tandem_mm's head first looks away (at the floor beside the
// robot); the operator places the soup can's model by hand where it stands (as POST
// /api/v1/world/objects does); the pick finds most of the region around the can unknown, turns
// the head to it, takes a frame and plans on the new world model, and lifts the can.
TEST(PerceivedPick, LooksAtTheUnknownRegionAroundTheTargetBeforeTheArmMoves) {
  const auto w = testing::DefaultWorld::Load();
  render::RenderThread render(render::RendererParams{});
  scene::Scene can_only = w.scene;
  std::erase_if(can_only.objects, [](const scene::SceneObject& o) { return o.name != "soup_can"; });
  const grasp::ObjectDatabase db = grasp::ObjectDatabase::FromScene(can_only);
  PickRunner runner(w.scene, *w.robot, w.q_home, PickRunnerParamsFor(*w.robot));
  runner.Settle();
  const HeadOutcome away = runner.PointHead({0.3, -1.6, 0.0});
  ASSERT_TRUE(away.success()) << away.reason;

  const sensor::HeadCamera camera(w.scene, *w.robot, render, sensor::RgbdCameraParams::Kinect());
  perception::WorldModel model;
  int frames = 0;
  auto look = [&](const std::vector<double>& q) {
    Snapshot snap = camera.Capture(q, sim::TrueObjectPoses(runner.world()), true, 5 + frames);
    snap.id = "snap-" + std::to_string(++frames);
    model.Update(snap, scene::RobotBodyBoxes(*w.robot, q, w.scene.robot.X_WB, 0.03));
    return PlanningWorldFrom(model, db, w.scene.robot);
  };
  look(runner.world().joint_positions());
  int can = -1;
  for (size_t i = 0; i < w.scene.objects.size(); ++i) {
    if (w.scene.objects[i].name == "soup_can") can = static_cast<int>(i);
  }
  ASSERT_GE(can, 0);
  const int id = model.AddObject(PerceivedFit(
      *db.Find("soup_can"), sim::TrueObjectPoses(runner.world())[can], 1.0, "operator"));
  runner.SetPlanningWorld(PlanningWorldFrom(model, db, w.scene.robot));
  LookHooks hooks;
  hooks.unknown_fraction = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return model.UnknownFraction(lo, hi);
  };
  hooks.look = [&](const std::vector<double>& q) { return std::optional(look(q)); };
  runner.SetLook(hooks);

  PickRequest r;
  r.perceived_object = id;
  const PickOutcome o = runner.Run(r);
  ASSERT_TRUE(o.look.has_value());
  std::printf("look: unknown %.2f -> %.2f, head %s (pan %.2f, tilt %.2f); pick %s: %s\n",
              o.look->unknown_before, o.look->unknown_after, StatusName(o.look->head.status),
              o.look->head.pan_rad, o.look->head.tilt_rad, StatusName(o.status), o.reason.c_str());
  EXPECT_GT(o.look->unknown_before, 0.5) << "the head looked away: the region was unknown";
  EXPECT_TRUE(o.look->looked);
  EXPECT_EQ(o.look->head.status, HeadStatus::kDone) << o.look->head.reason;
  EXPECT_LT(o.look->unknown_after, 0.5);
  EXPECT_LT(o.look->unknown_after, o.look->unknown_before - 0.3);
  EXPECT_EQ(frames, 2) << "one frame before, one taken by the look";
  EXPECT_TRUE(o.lifted) << o.reason;
  EXPECT_EQ(o.object, "soup_can");
  // A second pick of the same region finds it known and does not look again.
  runner.SetPlanningWorld(PlanningWorldFrom(model, db, w.scene.robot));
  const PickOutcome again = runner.Run(r);
  ASSERT_TRUE(again.look.has_value());
  EXPECT_FALSE(again.look->looked);
  EXPECT_EQ(frames, 2);
}

}  // namespace
}  // namespace tandem::task

// The simulator's honesty checks (issue 12, item 6): an object can be invisible (physics has
// it, the camera does not see it) or non-physical (the camera sees it, physics does not have
// it). Scene files carry the flags; the renderer, the head camera and physics respect them.
#include <gtest/gtest.h>

#include <algorithm>

#include "../test_utilities/arm_world.h"
#include "render/draw_list.h"
#include "render/render_thread.h"
#include "scene/world.h"
#include "sensor/head_camera.h"
#include "sim/ground_truth.h"
#include "sim/sim_world.h"

namespace tandem::sim {
namespace {

using testing::Box;
using testing::LoadArm;
using testing::TableTop;

// A 10 cm block on the table at (x, y), and a 4 cm cube dropped onto it from above.
scene::Scene Stack(const scene::Scene& base, bool block_visible, bool block_physical) {
  scene::Scene s = base;
  scene::SceneObject block = Box({0.10f, 0.10f, 0.10f}, 0.5);
  block.name = "block";
  block.visible = block_visible;
  block.physical = block_physical;
  block.X_WO = Eigen::Translation3d(0.55, 0.25, TableTop(base)) * Eigen::Isometry3d::Identity();
  block.label = 1;
  scene::SceneObject cube = Box({0.04f, 0.04f, 0.04f}, 0.05);
  cube.name = "cube";
  cube.X_WO =
      Eigen::Translation3d(0.55, 0.25, TableTop(base) + 0.15) * Eigen::Isometry3d::Identity();
  cube.label = 2;
  s.objects = {block, cube};
  return s;
}

double CubeRestsAt(const scene::Scene& s, const scene::RobotModel& robot,
                   const std::vector<double>& q) {
  SimWorld world(s, robot, q);
  world.Settle(3.0);
  return sim::TrueObjectPoses(world)[1].translation().z() - TableTop(s);
}

TEST(HonestyFlags, AnInvisibleBlockHoldsTheCubeAndANonPhysicalOneLetsItThrough) {
  const auto w = LoadArm();
  EXPECT_NEAR(CubeRestsAt(Stack(w.scene, true, true), *w.robot, w.q_home), 0.10, 0.01);
  EXPECT_NEAR(CubeRestsAt(Stack(w.scene, false, true), *w.robot, w.q_home), 0.10, 0.01)
      << "invisible, but physics has it";
  EXPECT_NEAR(CubeRestsAt(Stack(w.scene, true, false), *w.robot, w.q_home), 0.0, 0.01)
      << "seen, but physics does not have it: the cube falls through to the table";
  // The non-physical block does not fall or move either.
  const scene::Scene ghost = Stack(w.scene, true, false);
  SimWorld world(ghost, *w.robot, w.q_home);
  world.Settle(3.0);
  EXPECT_LT(
      (sim::TrueObjectPoses(world)[0].translation() - ghost.objects[0].X_WO.translation()).norm(),
      1e-6);
}

TEST(HonestyFlags, TheCameraDoesNotSeeAnInvisibleObject) {
  const auto w = LoadArm();
  render::RenderThread render(render::RendererParams{});
  for (const bool visible : {true, false}) {
    const scene::Scene s = Stack(w.scene, visible, true);
    const auto items = render::BuildSceneDrawList(s, nullptr, nullptr);
    const long drawn = std::count_if(items.begin(), items.end(),
                                     [](const render::DrawItem& d) { return d.label == 1; });
    EXPECT_EQ(drawn, visible ? 1 : 0);
    const sensor::HeadCamera camera(s, *w.robot, render, sensor::RgbdCameraParams::Kinect());
    std::vector<Eigen::Isometry3d> X_WO;
    for (const auto& o : s.objects) X_WO.push_back(o.X_WO);
    const Snapshot snap = camera.Capture(w.q_home, X_WO, false, 1);
    ASSERT_TRUE(snap.labels);
    const auto& labels = snap.labels->vector();
    const long block_px = std::count(labels.begin(), labels.end(), 1);
    if (visible) {
      EXPECT_GT(block_px, 100);
    } else {
      EXPECT_EQ(block_px, 0) << "the camera saw an invisible object";
    }
  }
}

TEST(HonestyFlags, SceneFilesCarryTheFlagsAndRefuseAnObjectThatIsNeither) {
  scene::Scene s = scene::LoadSceneFile(scene::DefaultScenePath());
  ASSERT_GE(s.objects.size(), 2u);
  s.objects[0].visible = false;
  s.objects[1].physical = false;
  std::string text = scene::SceneToJson(s);
  EXPECT_NE(text.find("\"visible\": false"), std::string::npos);
  EXPECT_NE(text.find("\"physical\": false"), std::string::npos);
  const auto dir = scene::DefaultScenePath().parent_path();
  const scene::Scene back = scene::ParseScene(text, dir);
  EXPECT_FALSE(back.objects[0].visible);
  EXPECT_TRUE(back.objects[0].physical);
  EXPECT_TRUE(back.objects[1].visible);
  EXPECT_FALSE(back.objects[1].physical);
  EXPECT_TRUE(back.objects[2].visible && back.objects[2].physical);
  // Neither seen nor there: refused, naming the object.
  s.objects[0].physical = false;
  text = scene::SceneToJson(s);
  try {
    scene::ParseScene(text, dir);
    ADD_FAILURE() << "accepted an object neither visible nor physical";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("objects[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::sim

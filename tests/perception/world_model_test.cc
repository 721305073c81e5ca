// The perceived world model (issue 12) on the default scene as the robot's head camera sees it
// (rendered, noise-free and with the Kinect model) and on synthetic frames: the support and
// its extents, the self-filter, occupancy with free space along the rays, fitted objects that
// explain their points, removal, and clearing. The scene's truth is used here only to judge.
#include "perception/world_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "../test_utilities/default_world.h"
#include "render/render_thread.h"
#include "scene/body_boxes.h"
#include "sensor/head_camera.h"

namespace tandem::perception {
namespace {

struct Seen {
  testing::DefaultWorld w = testing::DefaultWorld::Load();
  Snapshot snap;
  std::vector<OrientedBox> body;
};

Seen SeeDefaultScene(bool noise) {
  Seen s;
  render::RenderThread render(render::RendererParams{});
  const sensor::HeadCamera camera(s.w.scene, *s.w.robot, render,
                                  sensor::RgbdCameraParams::Kinect());
  std::vector<Eigen::Isometry3d> X_WO;
  for (const auto& o : s.w.scene.objects) X_WO.push_back(o.X_WO);
  s.snap = camera.Capture(s.w.q_home, X_WO, noise, 7);
  s.snap.id = "snap-1";
  s.body = scene::RobotBodyBoxes(*s.w.robot, s.w.q_home, s.w.scene.robot.X_WB, 0.02);
  return s;
}

// The table top's height in the scene file (truth, for judging only).
double TableTop(const scene::Scene& sc) { return sc.table.X_WT.translation().z(); }

TEST(WorldModel, TheTableIsOneSupportAtItsHeightWithinItsExtents) {
  for (const bool noise : {false, true}) {
    SCOPED_TRACE(noise ? "Kinect noise" : "noise-free");
    Seen s = SeeDefaultScene(noise);
    WorldModel wm;
    const WorldModelUpdate up = wm.Update(s.snap, s.body);
    ASSERT_TRUE(up.support_found);
    ASSERT_EQ(wm.supports().size(), 1u);
    const PerceivedSupport& t = wm.supports()[0];
    EXPECT_EQ(t.plane.source, "ransac");
    EXPECT_EQ(t.snapshot_id, "snap-1");
    EXPECT_GT(t.plane.n_W.z(), 0.99) << "a level table";
    EXPECT_NEAR(t.height_m, TableTop(s.w.scene), 0.01);
    // What the camera sees of the table: no more than the table, and most of its width.
    const Eigen::Vector2d size = s.w.scene.table.size_m;
    EXPECT_LE(t.extent_m.x(), size.maxCoeff() + 0.03);
    EXPECT_GT(t.extent_m.x(), 0.5 * size.maxCoeff());
    EXPECT_GE(t.hull_W.size(), 3u);
    // Every object stands on it; a point beside the table does not.
    for (const auto& o : s.w.scene.objects) {
      const auto under = wm.SupportUnder(o.X_WO.translation() + Eigen::Vector3d(0, 0, 0.02));
      EXPECT_TRUE(under) << o.name;
    }
    const Eigen::Vector3d beside =
        s.w.scene.table.X_WT * Eigen::Vector3d(0, size.y() * 0.5 + 0.3, 0.02);
    EXPECT_FALSE(wm.SupportUnder(beside));
    EXPECT_GT(up.on_supports, 1000);
    EXPECT_LT(up.total_ms, 2000);
  }
}

TEST(WorldModel, ObjectsAreOccupiedAndTheRaysToTheTableAreFree) {
  Seen s = SeeDefaultScene(false);
  WorldModel wm;
  const WorldModelUpdate up = wm.Update(s.snap, s.body);
  EXPECT_GT(up.occupied, 500);
  int seen = 0;
  for (const auto& o : s.w.scene.objects) {
    // Each object's visible surface is occupied within a few cm of its origin and top.
    const Eigen::AlignedBox3f b = o.mesh->Bounds();
    const Eigen::Vector3d mid = o.X_WO * (0.5 * (b.min() + b.max())).cast<double>();
    const double r = 0.5 * b.sizes().cast<double>().norm() + 0.01;
    seen += wm.SphereHitsOccupied(mid, r) ? 1 : 0;
  }
  EXPECT_EQ(seen, static_cast<int>(s.w.scene.objects.size()));
  // Halfway from the camera to a point of the table top low in the middle of the image: free.
  // (The label image and the table's height, truth, only pick the pixel.)
  ASSERT_TRUE(s.snap.labels);
  const auto& k = s.snap.intrinsics;
  const int u = s.snap.depth_m.width() / 2;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool found = false;
  for (int v = s.snap.depth_m.height() - 1; v > 0 && !found; --v) {
    const float z = s.snap.depth_m.at(u, v);
    if (s.snap.labels->at(u, v) != s.w.scene.table.label || !(z > 0)) continue;
    p_W = s.snap.X_WC * k.Backproject(u, v, z);
    found = std::abs(p_W.z() - TableTop(s.w.scene)) < 0.002 &&
            s.snap.labels->at(u, v - 20) == s.w.scene.table.label;
  }
  ASSERT_TRUE(found);
  const Eigen::Vector3d half = 0.5 * (s.snap.X_WC.translation() + p_W);
  EXPECT_EQ(wm.At(half), Occupancy::kFree);
  // The table's own surface is explained by the support, not an obstacle.
  EXPECT_NE(wm.At(p_W), Occupancy::kOccupied);
  // Under the middle of the table top nothing was seen.
  const Eigen::Vector3d under = s.w.scene.table.X_WT * Eigen::Vector3d(0, 0, -0.15);
  EXPECT_EQ(wm.At(under), Occupancy::kUnknown);
}

TEST(WorldModel, TheDistanceFieldAndSphereChecksSeeWhatTheCameraSaw) {
  Seen s = SeeDefaultScene(false);
  WorldModel wm;
  wm.Update(s.snap, s.body);
  const double far = wm.params().max_distance_m;
  // 3 cm over the highest occupied voxel on each object the nearest obstacle is that voxel;
  // high over the table and out of the field it is "far".
  const std::vector<Eigen::Vector3d> voxels = wm.OccupiedVoxels();
  for (const auto& o : s.w.scene.objects) {
    const Eigen::AlignedBox3f b = o.mesh->Bounds();
    std::optional<Eigen::Vector3d> top;
    for (const auto& v : voxels) {
      const Eigen::Vector3f v_O = (o.X_WO.inverse() * v).cast<float>();
      if (b.exteriorDistance(v_O) < 0.01f && (!top || v.z() > top->z())) top = v;
    }
    ASSERT_TRUE(top) << o.name;
    EXPECT_LT(wm.ObstacleDistance(*top + Eigen::Vector3d(0, 0, 0.03)), 0.03 + 0.02) << o.name;
  }
  const Eigen::Vector3d high = s.w.scene.table.X_WT * Eigen::Vector3d(0, 0, 0.9);
  EXPECT_GT(wm.ObstacleDistance(high), 0.2);
  EXPECT_EQ(wm.ObstacleDistance({50, 50, 50}), far);
  // A sphere in the table top hits the support; a small one in the air over it does not.
  const Eigen::Vector3d in_table = s.w.scene.table.X_WT * Eigen::Vector3d(0.1, 0.1, -0.01);
  EXPECT_TRUE(wm.SpheresHitObstacles({{in_table, 0.02}}));
  EXPECT_FALSE(wm.SpheresHitObstacles({{high, 0.02}}));
  // Covering spheres of a box contain its corners.
  OrientedBox box;
  box.X_WB = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  box.half_extents_m = Eigen::Vector3d(0.2, 0.03, 0.05);
  const auto spheres = CoveringSpheres(box);
  EXPECT_GE(spheres.size(), 4u);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner = box.X_WB * box.half_extents_m.cwiseProduct(Eigen::Vector3d(
                                                  c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1));
    bool covered = false;
    for (const auto& sp : spheres) covered |= (corner - sp.center_W).norm() <= sp.radius_m + 1e-9;
    EXPECT_TRUE(covered) << c;
  }
}

TEST(WorldModel, TheSelfFilterDropsThePointsOnTheRobotsBody) {
  // A wall 1 m in front of a camera at the origin looking along world x, and a "link" box
  // covering the middle of the view at 0.99-1.01 m.
  Snapshot snap;
  snap.intrinsics = CameraIntrinsics::FromHorizontalFov(160, 120, 60 * M_PI / 180);
  snap.depth_m = DepthImage(160, 120, 1, 1.0f);
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z along world x, y down
  snap.X_WC.linear() = R;
  OrientedBox link;
  link.X_WB.translation() = Eigen::Vector3d(1.0, 0, 0);
  link.half_extents_m = Eigen::Vector3d(0.05, 0.2, 0.2);
  WorldModelParams p;
  p.pixel_stride = 1;
  p.plane_min_inliers = 100000;  // no support from this frame: every point is unexplained
  WorldModel with(p), without(p);
  const WorldModelUpdate a = with.Update(snap, {link});
  const WorldModelUpdate b = without.Update(snap, {});
  EXPECT_EQ(a.points, 160 * 120);
  EXPECT_GT(a.self_filtered, 1000);
  EXPECT_EQ(a.occupied, a.points - a.self_filtered);
  EXPECT_EQ(b.self_filtered, 0);
  // The body's points were dropped: behind the "link" nothing was seen.
  EXPECT_NE(with.At({1.0, 0, 0}), Occupancy::kOccupied);
  EXPECT_EQ(without.At({1.0, 0, 0}), Occupancy::kOccupied);
}

TEST(WorldModel, AFittedObjectExplainsItsPointsAndCanBeRemoved) {
  Seen s = SeeDefaultScene(false);
  WorldModel wm;
  wm.Update(s.snap, s.body);
  const scene::SceneObject& can = s.w.scene.objects[0];
  const Eigen::AlignedBox3f b = can.mesh->Bounds();
  PerceivedObject fit;
  fit.model = can.name;
  fit.X_WO = can.X_WO;  // as a perfect fit would have it
  fit.fitness = 0.9;
  fit.snapshot_id = "snap-1";
  fit.box_min_O = b.min().cast<double>();
  fit.box_max_O = b.max().cast<double>();
  const Eigen::Vector3d mid = can.X_WO * (0.5 * (b.min() + b.max())).cast<double>();
  const double r = 0.5 * b.sizes().cast<double>().maxCoeff();
  ASSERT_TRUE(wm.SphereHitsOccupied(mid, r));
  const int id = wm.AddObject(fit);
  EXPECT_EQ(wm.objects().size(), 1u);
  EXPECT_FALSE(wm.SphereHitsOccupied(mid, r)) << "its voxels are the fitted model's now";
  // The next frame's points on it are explained, not occupied.
  const WorldModelUpdate again = wm.Update(s.snap, s.body);
  EXPECT_GT(again.on_objects, 50);
  EXPECT_FALSE(wm.SphereHitsOccupied(mid, r));
  EXPECT_TRUE(wm.RemoveObject(id));
  EXPECT_FALSE(wm.RemoveObject(id));
  EXPECT_TRUE(wm.objects().empty());
  wm.Update(s.snap, s.body);
  EXPECT_TRUE(wm.SphereHitsOccupied(mid, r)) << "a removed fit is occupancy again";
  // Clearing a box (a grasped object's) frees what it holds.
  const Eigen::Vector3d lo = mid - Eigen::Vector3d::Constant(r + 0.02);
  const Eigen::Vector3d hi = mid + Eigen::Vector3d::Constant(r + 0.02);
  wm.ClearBox(lo, hi);
  EXPECT_FALSE(wm.SphereHitsOccupied(mid, r));
}

TEST(WorldModel, AFitTheCameraSeesThroughIsForgottenAndOneItSeesStays) {
  Seen s = SeeDefaultScene(true);
  WorldModel wm;
  wm.Update(s.snap, s.body);
  const scene::SceneObject& cup = s.w.scene.objects[1];
  ASSERT_EQ(cup.name, "coffee_cup");
  const Eigen::AlignedBox3f b = cup.mesh->Bounds();
  PerceivedObject fit;
  fit.model = cup.name;
  fit.X_WO = cup.X_WO;
  fit.box_min_O = b.min().cast<double>();
  fit.box_max_O = b.max().cast<double>();
  const int kept = wm.AddObject(fit);
  // The same model where the table is bare (the cup was carried away from there).
  fit.X_WO.translation() = s.w.scene.table.X_WT * Eigen::Vector3d(0.25, 0.0, 0.0);
  const int gone = wm.AddObject(fit);
  const WorldModelUpdate up = wm.Update(s.snap, s.body);
  EXPECT_EQ(up.objects_forgotten, 1);
  ASSERT_EQ(wm.objects().size(), 1u);
  EXPECT_EQ(wm.objects()[0].id, kept);
  EXPECT_FALSE(wm.RemoveObject(gone));
}

TEST(WorldModel, TheOperatorsSupportStaysAndBadParamsNameTheField) {
  Seen s = SeeDefaultScene(false);
  WorldModel wm;
  SupportSurface op;
  op.n_W = Eigen::Vector3d::UnitZ();
  op.d = -TableTop(s.w.scene);
  wm.SetOperatorSupport(op, "snap-0");
  wm.Update(s.snap, s.body);
  ASSERT_EQ(wm.supports().size(), 1u) << "the frame's plane is the operator's table";
  EXPECT_EQ(wm.supports()[0].plane.source, "operator");
  WorldModelParams bad;
  bad.voxel_m = 0.5;
  try {
    WorldModel m(bad);
    ADD_FAILURE() << "accepted voxel_m 0.5";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_m"), std::string::npos) << e.what();
  }
  // A frame without depth changes nothing.
  Snapshot empty;
  EXPECT_EQ(wm.Update(empty).points, 0);
}

}  // namespace
}  // namespace tandem::perception

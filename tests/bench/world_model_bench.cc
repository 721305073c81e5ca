// World-model benchmark (issue 12): one update per 640x480 head-camera snapshot of the
// default scene (Kinect noise): self-filter against the robot's padded link boxes, the
// support plane and its hull, and the occupancy insert with free space along the rays.
// Median of N updates into a fresh model and into one that already holds the scene, with the
// step split; baseline in the same run: OctoMap's own insertPointCloud of the same points
// (every end occupied, discretized rays).
// Prints; asserts nothing.
//
//   build/tests/bench/world_model_bench [--runs N (15)]
#include <malloc.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../test_utilities/default_world.h"
#include "common/stopwatch.h"
#include "perception/world_model.h"
#include "render/render_thread.h"
#include "scene/body_boxes.h"
#include "sensor/head_camera.h"
#include "sim/collision_checker.h"
#include "task/planning_world.h"

namespace {

namespace tp = tandem::perception;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Steps {
  std::vector<double> self, planes, occupancy, field, insert, total;
  void Add(const tp::WorldModelUpdate& u) {
    self.push_back(u.self_filter_ms);
    planes.push_back(u.planes_ms);
    occupancy.push_back(u.occupancy_ms);
    field.push_back(u.field_ms);
    insert.push_back(u.self_filter_ms + u.planes_ms + u.occupancy_ms);
    total.push_back(u.total_ms);
  }
  void Print(const char* what) const {
    std::printf(
        "%-24s self-filter + plane + octomap %6.1f ms (%4.1f + %4.1f + %5.1f) | distance field "
        "%5.1f | all %6.1f\n",
        what, Median(insert), Median(self), Median(planes), Median(occupancy), Median(field),
        Median(total));
  }
};

}  // namespace

int main(int argc, char** argv) {
  // The workstation's allocator settings (tandem's main), so big buffers are reused.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  int runs = 15;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
  const auto w = tandem::testing::DefaultWorld::Load();
  tandem::render::RenderThread render(tandem::render::RendererParams{});
  const tandem::sensor::HeadCamera camera(w.scene, *w.robot, render,
                                          tandem::sensor::RgbdCameraParams::Kinect());
  std::vector<Eigen::Isometry3d> X_WO;
  for (const auto& o : w.scene.objects) X_WO.push_back(o.X_WO);
  const tandem::Snapshot snap = camera.Capture(w.q_home, X_WO, true, 1);
  const auto body = tandem::scene::RobotBodyBoxes(*w.robot, w.q_home, w.scene.robot.X_WB, 0.02);
  std::printf(
      "world_model_bench: default scene, %dx%d Kinect-noise snapshot, %zu body boxes, "
      "%d runs each\n",
      snap.depth_m.width(), snap.depth_m.height(), body.size(), runs);

  std::printf("voxels %.1f cm (the default), free space recorded up to %.1f m over the support\n",
              100 * tp::WorldModelParams{}.voxel_m, tp::WorldModelParams{}.free_height_m);
  Steps fresh, again;
  tp::WorldModelUpdate last;
  for (int r = 0; r < runs; ++r) {
    tp::WorldModel wm;
    last = wm.Update(snap, body);
    fresh.Add(last);
  }
  tp::WorldModel kept;
  kept.Update(snap, body);
  for (int r = 0; r < runs; ++r) again.Add(kept.Update(snap, body));
  std::printf(
      "points %d (stride 4), self-filtered %d, on the support %d, occupied %d; "
      "support %s, %zu voxels known, %zu occupied\n",
      last.points, last.self_filtered, last.on_supports, last.occupied,
      last.support_found ? "found" : "none", kept.KnownVoxels(), kept.OccupiedVoxelCount());
  fresh.Print("update, fresh model");
  again.Print("update, model holds it");
  std::printf("target: self-filter + planes + octomap insert under 60 ms: %s\n",
              Median(fresh.insert) < 60 ? "met" : "NOT met");

  // The same at 1 cm voxels.
  tp::WorldModelParams fine;
  fine.voxel_m = 0.01;
  Steps cm;
  for (int r = 0; r < runs; ++r) {
    tp::WorldModel wm(fine);
    cm.Add(wm.Update(snap, body));
  }
  cm.Print("update, 1 cm voxels");

  // Baseline: OctoMap's own insertPointCloud of the same points (stride 4, within range, all
  // ends occupied, discretized rays), into a fresh tree at the same resolution.
  const tp::WorldModelParams def;
  octomap::Pointcloud scan;
  const auto& k = snap.intrinsics;
  for (int v = 0; v < snap.depth_m.height(); v += def.pixel_stride) {
    for (int u = 0; u < snap.depth_m.width(); u += def.pixel_stride) {
      const float z = snap.depth_m.at(u, v);
      if (!(z > 0) || z > def.max_range_m) continue;
      const Eigen::Vector3d p = snap.X_WC * k.Backproject(u, v, z);
      scan.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                     static_cast<float>(p.z()));
    }
  }
  const Eigen::Vector3d o = snap.X_WC.translation();
  std::vector<double> base;
  for (int r = 0; r < runs; ++r) {
    octomap::OcTree tree(def.voxel_m);
    const tandem::Stopwatch sw;
    tree.insertPointCloud(scan, octomap::point3d(o.x(), o.y(), o.z()), def.max_range_m, false,
                          true);
    base.push_back(sw.ms());
  }
  std::printf("baseline: octomap insertPointCloud of the same %zu points, median %6.1f ms\n",
              scan.size(), Median(base));
  std::printf("ratio (self-filter + plane + octomap) / baseline: %.2fx\n",
              Median(fresh.insert) / Median(base));

  // Collision checks at random arm configurations: the robot's link boxes as covering spheres
  // against the world model (what the robot perceived) vs sim::CollisionChecker (Bullet, the
  // true meshes and poses: the current checker), each timed per call, in the same run.
  tandem::sim::CollisionChecker truth(w.scene, *w.robot, {w.q_home});
  std::mt19937_64 rng(1);
  std::vector<std::vector<double>> qs(1000, w.q_home);
  for (auto& q : qs) {
    for (const auto& name : tandem::testing::ArmJoints()) {
      const auto& j = w.robot->joints()[*w.robot->FindJoint(name)];
      q[j.q_index] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
  }
  // As the true-mesh checker disables pairs in contact at home, links whose boxes touch the
  // model at home (the base over the perceived floor) are left out.
  std::vector<int> link_of;
  std::vector<bool> skip(w.robot->links().size(), false);
  const auto home =
      tandem::scene::RobotBodyBoxes(*w.robot, w.q_home, w.scene.robot.X_WB, 0, &link_of);
  for (size_t i = 0; i < home.size(); ++i) {
    if (kept.SpheresHitObstacles(tandem::CoveringSpheres(home[i]), 0.01)) skip[link_of[i]] = true;
  }
  int skipped = 0;
  for (bool b : skip) skipped += b;
  // What planning checks since issue 12, item 3: the Bullet checker on the planning world (the
  // support as a top, the occupied voxels as boxes merged along x, self-collision too).
  const tandem::task::PlanningWorld pw =
      tandem::task::PlanningWorldFrom(kept, tandem::grasp::ObjectDatabase{}, w.scene.robot);
  tandem::sim::CollisionCheckerParams cp;
  cp.include_table = pw.has_support;
  cp.table_legs = false;
  tandem::sim::CollisionChecker planning(pw.scene, *w.robot, {w.q_home}, cp);
  planning.SetOccupancy(pw.voxels_W, pw.voxel_m);
  std::vector<double> t_model, t_truth, t_planning;
  int hits_model = 0, hits_truth = 0, agree = 0, hits_planning = 0;
  for (const auto& q : qs) {
    tandem::Stopwatch sw;
    std::vector<tandem::Sphere> spheres;
    const auto boxes = tandem::scene::RobotBodyBoxes(*w.robot, q, w.scene.robot.X_WB, 0, &link_of);
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (skip[link_of[i]]) continue;
      const auto c = tandem::CoveringSpheres(boxes[i]);
      spheres.insert(spheres.end(), c.begin(), c.end());
    }
    const bool m = kept.SpheresHitObstacles(spheres, 0.01);
    t_model.push_back(1e3 * sw.ms());
    sw = tandem::Stopwatch();
    const bool t = truth.InCollision(q, 0.01);
    t_truth.push_back(1e3 * sw.ms());
    sw = tandem::Stopwatch();
    hits_planning += planning.InCollision(q, 0.01);
    t_planning.push_back(1e3 * sw.ms());
    hits_model += m;
    hits_truth += t;
    agree += m == t;
  }
  std::printf(
      "collision check, %zu random arm configurations, 1 cm padding: world model %.1f us "
      "median (target < 50 us), true-mesh Bullet checker %.1f us (%.2fx); in collision: "
      "model %d, truth %d, agree %d (the model checks no self-collision and knows only what the "
      "camera saw, the truth checks both against the true meshes; %d links touching the model "
      "at home left out)\n",
      qs.size(), Median(t_model), Median(t_truth), Median(t_model) / Median(t_truth), hits_model,
      hits_truth, agree, skipped);
  std::printf(
      "planning's checker on the perceived world (Bullet: the support top, fits; %zu voxels: a "
      "distance field first, exact Bullet boxes where it flags a link): %.1f us median (target < "
      "50 us), %.2fx the true-mesh "
      "checker; in collision %d\n",
      pw.voxels_W.size(), Median(t_planning), Median(t_planning) / Median(t_truth), hits_planning);
  return 0;
}

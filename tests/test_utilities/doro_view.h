#pragma once
// The Doro's head camera (Kinect noise) on a scene at a given tilt, and a scene's table raised or
// lowered with what stands on it: for the paper 002 tests and benchmark.

#include <cstdint>
#include <vector>

#include "common/snapshot.h"
#include "render/render_thread.h"
#include "scene/kinematics.h"
#include "scene/robot_model.h"
#include "scene/scene_robot.h"
#include "scene/world.h"
#include "sensor/head_camera.h"

namespace tandem::testing {

/** The scene's table (and the objects on it, the truth the camera renders) at `height_m`. */
inline scene::Scene WithTableAt(scene::Scene sc, double height_m) {
  const double dz = height_m - sc.table.height_m;
  sc.table.height_m = height_m;
  sc.table.X_WT.translation().z() += dz;
  for (auto& o : sc.objects) o.X_WO.translation().z() += dz;
  return sc;
}

/** A noisy Kinect frame of the head camera with the scene's initial joints and the head tilted
 * `tilt_rad`. */
inline Snapshot SeeAtTilt(const scene::Scene& sc, const scene::RobotModel& robot, double tilt_rad,
                          uint32_t seed) {
  render::RenderThread render(render::RendererParams{});
  const sensor::HeadCamera camera(sc, robot, render, sensor::RgbdCameraParams::Kinect());
  std::vector<double> q = scene::InitialJointPositions(robot, sc.robot);
  scene::SetJointPosition(robot, "head_tilt_joint", tilt_rad, q);
  std::vector<Eigen::Isometry3d> X_WO;
  for (const auto& o : sc.objects) X_WO.push_back(o.X_WO);
  return camera.Capture(q, X_WO, /*noise=*/true, seed);
}

}  // namespace tandem::testing

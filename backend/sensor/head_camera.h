#pragma once
/**
 * @file The robot's simulated head camera in a scene: from the robot's joint positions and
 * the objects' poses (the physics state), the frame the sensor sees. One place knows which
 * link carries the camera, how the scene is drawn for it and which labels are glass-like;
 * the workstation and the experiments both capture through it.
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "common/snapshot.h"
#include "render/draw_list.h"
#include "render/render_thread.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "sensor/simulated_camera.h"

namespace tandem::sensor {

class HeadCamera {
 public:
  /**
   * `scene` is copied (meshes are shared); `robot` and `render` must outlive this. Throws
   * std::invalid_argument when scene.robot.camera_frame is not a link of `robot`, or for
   * invalid camera params.
   */
  HeadCamera(const scene::Scene& scene, const scene::RobotModel& robot,
             render::RenderThread& render, const RgbdCameraParams& params);

  /** The optical frame's pose (world) for the robot at `q` (full positions, model order). */
  Eigen::Isometry3d Pose(const std::vector<double>& q) const;
  /**
   * The scene drawn with the robot at `q` and object k at X_WO[k] (X_WO.size() must be the
   * scene's object count, else std::invalid_argument).
   */
  std::vector<render::DrawItem> DrawList(const std::vector<double>& q,
                                         const std::vector<Eigen::Isometry3d>& X_WO) const;
  /** Captures `items` from X_WC with the scene's label names and glass-like labels. */
  Snapshot Capture(const std::vector<render::DrawItem>& items, const Eigen::Isometry3d& X_WC,
                   bool noise, uint64_t seed, CaptureTiming* timing = nullptr) const;
  /** Capture(DrawList(q, X_WO), Pose(q), ...): what the head camera sees in that state. */
  Snapshot Capture(const std::vector<double>& q, const std::vector<Eigen::Isometry3d>& X_WO,
                   bool noise, uint64_t seed, CaptureTiming* timing = nullptr) const;

  const RgbdCameraParams& params() const { return camera_.params(); }
  /** The link the camera is mounted on (index into robot.links()). */
  int link() const { return link_; }

 private:
  scene::Scene scene_;
  const scene::RobotModel& robot_;
  render::SceneGeometry geometry_;
  SimulatedRgbdCamera camera_;
  std::vector<bool> translucent_by_label_;
  std::vector<std::string> label_names_;
  int link_ = -1;
};

}  // namespace tandem::sensor

#include "sensor/head_camera.h"

#include <algorithm>
#include <stdexcept>

#include "scene/kinematics.h"

namespace tandem::sensor {

HeadCamera::HeadCamera(const scene::Scene& scene, const scene::RobotModel& robot,
                       render::RenderThread& render, const RgbdCameraParams& params)
    : scene_(scene),
      robot_(robot),
      geometry_(render::BuildSceneGeometry(scene)),
      camera_(render, params) {
  const auto link = robot_.FindLink(scene_.robot.camera_frame);
  if (!link) {
    throw std::invalid_argument("robot.camera_frame '" + scene_.robot.camera_frame +
                                "' is not a link of " + robot_.name());
  }
  link_ = *link;
  // Label k names object k; the table comes after the objects.
  label_names_.assign(1, "");
  translucent_by_label_.assign(1, false);
  for (const auto& obj : scene_.objects) {
    label_names_.resize(std::max<size_t>(label_names_.size(), obj.label + 1));
    translucent_by_label_.resize(label_names_.size(), false);
    label_names_[obj.label] = obj.name;
    translucent_by_label_[obj.label] = obj.material == scene::Material::kTranslucent;
  }
  label_names_.resize(std::max<size_t>(label_names_.size(), scene_.table.label + 1));
  translucent_by_label_.resize(label_names_.size(), false);
  label_names_[scene_.table.label] = "table";
}

Eigen::Isometry3d HeadCamera::Pose(const std::vector<double>& q) const {
  return scene::ForwardKinematics(robot_, q, scene_.robot.X_WB)[link_];
}

std::vector<render::DrawItem> HeadCamera::DrawList(
    const std::vector<double>& q, const std::vector<Eigen::Isometry3d>& X_WO) const {
  if (X_WO.size() != scene_.objects.size()) {
    throw std::invalid_argument("HeadCamera::DrawList: " + std::to_string(X_WO.size()) +
                                " object poses for a scene of " +
                                std::to_string(scene_.objects.size()));
  }
  scene::Scene now = scene_;  // small: meshes are shared
  for (size_t i = 0; i < now.objects.size(); ++i) now.objects[i].X_WO = X_WO[i];
  const auto X_WL = scene::ForwardKinematics(robot_, q, scene_.robot.X_WB);
  return render::BuildSceneDrawList(now, &robot_, &X_WL, {}, &geometry_);
}

Snapshot HeadCamera::Capture(const std::vector<render::DrawItem>& items,
                             const Eigen::Isometry3d& X_WC, bool noise, uint64_t seed,
                             CaptureTiming* timing) const {
  return camera_.Capture(items, X_WC, translucent_by_label_, label_names_, noise, seed, timing);
}

Snapshot HeadCamera::Capture(const std::vector<double>& q,
                             const std::vector<Eigen::Isometry3d>& X_WO, bool noise, uint64_t seed,
                             CaptureTiming* timing) const {
  return Capture(DrawList(q, X_WO), Pose(q), noise, seed, timing);
}

}  // namespace tandem::sensor

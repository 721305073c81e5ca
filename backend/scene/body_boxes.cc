#include "scene/body_boxes.h"

#include <stdexcept>
#include <string>

#include "scene/kinematics.h"

namespace tandem::scene {

std::vector<OrientedBox> RobotBodyBoxes(const RobotModel& robot, std::span<const double> q,
                                        const Eigen::Isometry3d& X_WB, double padding_m,
                                        std::vector<int>* link_of) {
  if (!(padding_m >= 0)) throw std::invalid_argument("padding_m must be >= 0");
  const std::vector<Eigen::Isometry3d> X_WL = ForwardKinematics(robot, q, X_WB);
  std::vector<OrientedBox> boxes;
  if (link_of != nullptr) link_of->clear();
  for (size_t i = 0; i < robot.links().size(); ++i) {
    const Link& link = robot.links()[i];
    const auto& shapes = link.collisions.empty() ? link.visuals : link.collisions;
    for (const VisualGeometry& g : shapes) {
      if (!g.mesh || g.mesh->positions.empty()) continue;
      const Eigen::AlignedBox3f bounds = g.mesh->Bounds();
      OrientedBox b;
      b.X_WB = X_WL[i] * g.X_LG * Eigen::Translation3d(bounds.center().cast<double>());
      b.half_extents_m = 0.5 * bounds.sizes().cast<double>() + Eigen::Vector3d::Constant(padding_m);
      boxes.push_back(b);
      if (link_of != nullptr) link_of->push_back(static_cast<int>(i));
    }
  }
  return boxes;
}

}  // namespace tandem::scene

#pragma once
/**
 * @file The robot's body as padded boxes at given joint positions: for each collision shape
 * (the visuals of a link without any), its bounding box in the shape's own frame, grown by
 * the padding and posed by forward kinematics. What the world model's self-filter drops.
 */

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "common/oriented_box.h"
#include "scene/robot_model.h"

namespace tandem::scene {

/**
 * `link_of` (when given) gets each box's link index (robot.links() order). Throws
 * std::invalid_argument for q of the wrong size or a negative padding.
 */
std::vector<OrientedBox> RobotBodyBoxes(const RobotModel& robot, std::span<const double> q,
                                        const Eigen::Isometry3d& X_WB, double padding_m,
                                        std::vector<int>* link_of = nullptr);

}  // namespace tandem::scene

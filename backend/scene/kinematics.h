#pragma once
/** @file Forward kinematics for any RobotModel. */

#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "scene/robot_model.h"

namespace tandem::scene {

/**
 * Poses X_WL of every link in the world for joint positions q (rad / m, RobotModel's q order)
 * with the root link at X_WB. Mimic joints follow their leader. Positions outside the limits
 * are used as given (callers clamp). Throws std::invalid_argument if q has the wrong size.
 */
std::vector<Eigen::Isometry3d> ForwardKinematics(
    const RobotModel& model, std::span<const double> q,
    const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

/** Pose of one named link; throws std::invalid_argument for an unknown link name. */
Eigen::Isometry3d LinkPose(const RobotModel& model, std::span<const double> q,
                           const std::string& link,
                           const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

/** A joint position vector by name: q[name] = value. Unknown names throw invalid_argument. */
void SetJointPosition(const RobotModel& model, const std::string& joint, double value,
                      std::vector<double>& q);

}  // namespace tandem::scene

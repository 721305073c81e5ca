#include "scene/kinematics.h"

#include <stdexcept>

namespace tandem::scene {
namespace {

/** Position of joint j: its own q entry, its leader's (mimic), or 0 (fixed, unsupported). */
double JointValue(const RobotModel& model, std::span<const double> q, int j) {
  const Joint& joint = model.joints()[j];
  if (joint.q_index >= 0) {
    return q[joint.q_index];
  }
  if (joint.mimic_joint >= 0) {
    return joint.mimic_multiplier * JointValue(model, q, joint.mimic_joint) + joint.mimic_offset;
  }
  return 0.0;
}

/** Motion of the child frame in the joint frame J for position `value`. */
Eigen::Isometry3d JointMotion(const Joint& joint, double value) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(value, joint.axis_J).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = value * joint.axis_J;
      break;
    default:  // fixed; floating and planar are held at zero (warned at load)
      break;
  }
  return X;
}

void CheckSize(const RobotModel& model, std::span<const double> q) {
  if (static_cast<int>(q.size()) != model.num_positions()) {
    throw std::invalid_argument("robot '" + model.name() + "': joint vector has " +
                                std::to_string(q.size()) + " entries, the model " +
                                std::to_string(model.num_positions()));
  }
}

}  // namespace

std::vector<Eigen::Isometry3d> ForwardKinematics(const RobotModel& model, std::span<const double> q,
                                                 const Eigen::Isometry3d& X_WB) {
  CheckSize(model, q);
  std::vector<Eigen::Isometry3d> X_WL(model.links().size(), X_WB);
  // Joints are in topological order, so each parent pose is final before its children.
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    X_WL[joint.child_link] = X_WL[joint.parent_link] * joint.X_PJ *
                             JointMotion(joint, JointValue(model, q, static_cast<int>(j)));
  }
  return X_WL;
}

Eigen::Isometry3d LinkPose(const RobotModel& model, std::span<const double> q,
                           const std::string& link, const Eigen::Isometry3d& X_WB) {
  const auto index = model.FindLink(link);
  if (!index) {
    throw std::invalid_argument("robot '" + model.name() + "' has no link '" + link + "'");
  }
  return ForwardKinematics(model, q, X_WB)[*index];
}

void SetJointPosition(const RobotModel& model, const std::string& joint, double value,
                      std::vector<double>& q) {
  CheckSize(model, q);
  const auto index = model.FindJoint(joint);
  if (!index) {
    throw std::invalid_argument("robot '" + model.name() + "' has no joint '" + joint + "'");
  }
  const int qi = model.joints()[*index].q_index;
  if (qi < 0) {
    throw std::invalid_argument("robot '" + model.name() + "': joint '" + joint +
                                "' has no position of its own (fixed, mimic or unsupported)");
  }
  q[qi] = value;
}

}  // namespace tandem::scene

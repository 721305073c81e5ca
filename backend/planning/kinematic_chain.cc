#include "planning/kinematic_chain.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace tandem::planning {
namespace {

using scene::JointType;

bool Moves(JointType type) {
  return type == JointType::kRevolute || type == JointType::kContinuous ||
         type == JointType::kPrismatic;
}

int FindLinkOrThrow(const scene::RobotModel& model, const std::string& name, const char* role) {
  const auto index = model.FindLink(name);
  if (!index) {
    throw std::invalid_argument("KinematicChain: robot '" + model.name() + "' has no " + role +
                                " link '" + name + "'");
  }
  return *index;
}

}  // namespace

KinematicChain::KinematicChain(const scene::RobotModel& model, const std::string& base_link,
                               const std::string& tip_link)
    : model_(&model),
      base_link_(FindLinkOrThrow(model, base_link, "base")),
      tip_link_(FindLinkOrThrow(model, tip_link, "tip")) {
  // Walk up from the tip; the base must be met before the root.
  int link = tip_link_;
  while (link != base_link_) {
    const int j = model.links()[link].parent_joint;
    if (j < 0) {
      std::string message = "KinematicChain: link '" + tip_link;
      message += "' is not below '" + base_link;
      message += "' in robot '" + model.name() + "'";
      throw std::invalid_argument(message);
    }
    if (Moves(model.joints()[j].type)) path_joints_.push_back(j);
    link = model.joints()[j].parent_link;
  }
  std::reverse(path_joints_.begin(), path_joints_.end());
  for (const int j : path_joints_) {
    const scene::Joint& joint = model.joints()[j];
    if (joint.q_index < 0) continue;  // mimic: folded into its leader's column
    variable_joints_.push_back(j);
    q_indices_.push_back(joint.q_index);
    const bool continuous = joint.type == JointType::kContinuous;
    continuous_.push_back(continuous);
    lower_.push_back(continuous ? -std::numbers::pi : joint.lower);
    upper_.push_back(continuous ? std::numbers::pi : joint.upper);
  }
}

Eigen::MatrixXd KinematicChain::Jacobian(const std::vector<Eigen::Isometry3d>& X_WL) const {
  TANDEM_DEMAND(X_WL.size() == model_->links().size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, num_variables());
  const Eigen::Vector3d p_WT = X_WL[tip_link_].translation();
  for (const int j : path_joints_) {
    const scene::Joint& joint = model_->joints()[j];
    // The column of the variable this joint follows, and how strongly.
    int leader = j;
    double gain = 1.0;
    if (joint.q_index < 0) {
      leader = joint.mimic_joint;
      gain = joint.mimic_multiplier;
    }
    const auto it = std::find(variable_joints_.begin(), variable_joints_.end(), leader);
    if (it == variable_joints_.end()) continue;  // its leader is off the chain: held
    const int col = static_cast<int>(it - variable_joints_.begin());
    const Eigen::Isometry3d X_WJ = X_WL[joint.parent_link] * joint.X_PJ;
    const Eigen::Vector3d a_W = X_WJ.linear() * joint.axis_J.normalized();
    if (joint.type == JointType::kPrismatic) {
      J.block<3, 1>(0, col) += gain * a_W;
    } else {
      J.block<3, 1>(0, col) += gain * a_W.cross(p_WT - X_WJ.translation());
      J.block<3, 1>(3, col) += gain * a_W;
    }
  }
  return J;
}

std::vector<double> KinematicChain::Extract(std::span<const double> q_full) const {
  TANDEM_DEMAND(static_cast<int>(q_full.size()) == model_->num_positions());
  std::vector<double> q(q_indices_.size());
  for (size_t i = 0; i < q.size(); ++i) q[i] = q_full[q_indices_[i]];
  return q;
}

void KinematicChain::Insert(std::span<const double> q_chain, std::vector<double>& q_full) const {
  TANDEM_DEMAND(q_chain.size() == q_indices_.size());
  TANDEM_DEMAND(static_cast<int>(q_full.size()) == model_->num_positions());
  for (size_t i = 0; i < q_chain.size(); ++i) q_full[q_indices_[i]] = q_chain[i];
}

}  // namespace tandem::planning

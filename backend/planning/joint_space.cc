#include "planning/joint_space.h"

#include <stdexcept>

#include "common/check.h"

namespace tandem::planning {

std::vector<double> JointSpace::Extract(const std::vector<double>& q_full) const {
  std::vector<double> q(q_indices.size());
  for (size_t i = 0; i < q.size(); ++i) {
    TANDEM_DEMAND(q_indices[i] >= 0 && q_indices[i] < static_cast<int>(q_full.size()));
    q[i] = q_full[q_indices[i]];
  }
  return q;
}

void JointSpace::Insert(const std::vector<double>& q_space, std::vector<double>& q_full) const {
  TANDEM_DEMAND(q_space.size() == q_indices.size());
  for (size_t i = 0; i < q_space.size(); ++i) {
    TANDEM_DEMAND(q_indices[i] >= 0 && q_indices[i] < static_cast<int>(q_full.size()));
    q_full[q_indices[i]] = q_space[i];
  }
}

void JointSpace::Validate() const {
  const size_t n = q_indices.size();
  if (n == 0 || names.size() != n || lower.size() != n || upper.size() != n ||
      max_velocity.size() != n || max_acceleration.size() != n) {
    throw std::invalid_argument(
        "JointSpace: names, q_indices, lower, upper, max_velocity and max_acceleration must "
        "have the same, non-zero size (q_indices has " +
        std::to_string(n) + ")");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!(lower[i] < upper[i]) || !(max_velocity[i] > 0) || !(max_acceleration[i] > 0)) {
      throw std::invalid_argument(
          "JointSpace: joint '" + names[i] + "' needs lower < upper (" + std::to_string(lower[i]) +
          ", " + std::to_string(upper[i]) + ") and positive velocity and acceleration limits (" +
          std::to_string(max_velocity[i]) + ", " + std::to_string(max_acceleration[i]) + ")");
    }
  }
}

JointSpace MakeJointSpace(const scene::RobotModel& model, const std::vector<std::string>& joints,
                          double continuous_range_rad, double default_velocity,
                          double acceleration_per_velocity_s) {
  JointSpace s;
  for (const std::string& name : joints) {
    const auto j = model.FindJoint(name);
    if (!j || model.joints()[*j].q_index < 0) {
      throw std::invalid_argument("MakeJointSpace: robot '" + model.name() + "' has no joint '" +
                                  name + "' with a position of its own");
    }
    const scene::Joint& joint = model.joints()[*j];
    const bool continuous = joint.type == scene::JointType::kContinuous;
    const double v = joint.velocity_limit > 0 ? joint.velocity_limit : default_velocity;
    s.names.push_back(name);
    s.q_indices.push_back(joint.q_index);
    s.lower.push_back(continuous ? -continuous_range_rad : joint.lower);
    s.upper.push_back(continuous ? continuous_range_rad : joint.upper);
    s.max_velocity.push_back(v);
    s.max_acceleration.push_back(acceleration_per_velocity_s * v);
    s.continuous.push_back(continuous);
  }
  s.Validate();
  return s;
}

}  // namespace tandem::planning

#pragma once
/** @file A serial chain of a RobotModel (base link -> tip link) with its analytic Jacobian. */

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "scene/robot_model.h"

namespace tandem::planning {

/**
 * The movable joints on the path from `base_link` to `tip_link` of a RobotModel, in order from
 * the base. Each chain variable is one position of the model (its q index); a mimic joint on
 * the chain adds its multiplier times its leader's column to the Jacobian when the leader is a
 * chain variable, and is held otherwise. Immutable; references the model, which must outlive it.
 */
class KinematicChain {
 public:
  /**
   * Throws std::invalid_argument naming the link when either is unknown, or when `tip_link`
   * is not a descendant of `base_link`.
   */
  KinematicChain(const scene::RobotModel& model, const std::string& base_link,
                 const std::string& tip_link);

  const scene::RobotModel& model() const { return *model_; }
  int base_link() const { return base_link_; }
  int tip_link() const { return tip_link_; }
  /** Number of chain variables (columns of the Jacobian). */
  int num_variables() const { return static_cast<int>(q_indices_.size()); }
  /** The model's q index of each chain variable, base first. */
  const std::vector<int>& q_indices() const { return q_indices_; }
  /** Joint index (into model().joints()) of each chain variable. */
  const std::vector<int>& variable_joints() const { return variable_joints_; }
  /** Limits of each chain variable (rad / m); a continuous joint gets [-pi, pi] here. */
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  /** True for a continuous (unlimited) revolute joint: its limits are not enforced. */
  const std::vector<bool>& is_continuous() const { return continuous_; }

  /**
   * Geometric Jacobian J_W (6 x num_variables: rows 0-2 linear velocity of the tip origin, rows
   * 3-5 angular velocity, both in world W) at link poses X_WL (ForwardKinematics of the full
   * model, any X_WB). Computed analytically from the joint axes, no finite differences.
   */
  Eigen::MatrixXd Jacobian(const std::vector<Eigen::Isometry3d>& X_WL) const;

  /** Reads the chain variables out of a full position vector. */
  std::vector<double> Extract(std::span<const double> q_full) const;
  /** Writes chain variables into a full position vector (size num_positions()). */
  void Insert(std::span<const double> q_chain, std::vector<double>& q_full) const;

 private:
  const scene::RobotModel* model_;
  int base_link_ = -1;
  int tip_link_ = -1;
  /** Every non-fixed joint on the path, base first (mimic joints included). */
  std::vector<int> path_joints_;
  std::vector<int> q_indices_;
  std::vector<int> variable_joints_;
  std::vector<double> lower_, upper_;
  std::vector<bool> continuous_;
};

}  // namespace tandem::planning

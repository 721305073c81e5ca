#pragma once
/** @file The joints a planner moves, with their position, velocity and acceleration limits. */

#include <functional>
#include <string>
#include <vector>

#include "scene/robot_model.h"

namespace tandem::planning {

/** A state validity check on a joint-space vector (JointSpace order): true = collision free. */
using ValidityFn = std::function<bool(const std::vector<double>&)>;

/**
 * The joints a planner moves: which model positions, their limits and their velocity and
 * acceleration limits. Values, cheap to copy.
 */
struct JointSpace {
  std::vector<std::string> names;
  /** q index of each variable in the model's position vector. */
  std::vector<int> q_indices;
  std::vector<double> lower, upper;      // rad or m
  std::vector<double> max_velocity;      // rad/s or m/s (> 0)
  std::vector<double> max_acceleration;  // rad/s^2 or m/s^2 (> 0)
  /**
   * Per variable: a continuous joint (no limits in the robot; here limited to a range of one
   * turn each side). A path may leave that range by whole turns: a straight line through +-pi,
   * or a plan started where an earlier one ended. Empty = none is.
   */
  std::vector<bool> continuous;

  int size() const { return static_cast<int>(q_indices.size()); }
  bool IsContinuous(int i) const {
    return static_cast<size_t>(i) < continuous.size() && continuous[static_cast<size_t>(i)];
  }
  /** Reads the variables out of a full position vector / writes them into one. */
  std::vector<double> Extract(const std::vector<double>& q_full) const;
  void Insert(const std::vector<double>& q_space, std::vector<double>& q_full) const;
  /** Throws std::invalid_argument naming the field when sizes disagree or a limit is bad. */
  void Validate() const;
};

/**
 * A JointSpace of named joints of `model`: limits from the URDF, continuous joints limited to
 * [-continuous_range_rad, +continuous_range_rad]; velocity limits from the URDF (or
 * `default_velocity` where it gives none) and acceleration = `acceleration_per_velocity_s`
 * times velocity (URDF has no acceleration limits). Throws std::invalid_argument for an
 * unknown joint or one without a position of its own (fixed, mimic).
 */
JointSpace MakeJointSpace(const scene::RobotModel& model, const std::vector<std::string>& joints,
                          double continuous_range_rad = 3.141592653589793,
                          double default_velocity = 1.0, double acceleration_per_velocity_s = 2.0);

}  // namespace tandem::planning

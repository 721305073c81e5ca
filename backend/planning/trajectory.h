#pragma once
/** @file Time parameterisation of a joint-space path under velocity and acceleration limits. */

#include <vector>

#include "planning/joint_space.h"

namespace tandem::planning {

/** One sample of a trajectory: time from its start, positions and velocities (space order). */
struct TrajectoryPoint {
  double time_s = 0;
  std::vector<double> q;
  std::vector<double> qdot;
};

/**
 * A time-stamped trajectory along a polyline in joint space. Each segment between waypoints
 * is a rest-to-rest trapezoidal (or triangular) velocity profile on the path parameter
 * s in [0, 1], q(s) = q_i + s (q_{i+1} - q_i): every joint moves in proportion, so they start
 * and stop together and the motion stays exactly on the straight segments the planner
 * checked (a blended profile such as TOTG would leave them). Immutable value.
 */
class Trajectory {
 public:
  Trajectory() = default;
  /**
   * Parameterises `path` (waypoints in `space` order) under space.max_velocity and
   * space.max_acceleration, scaled by `speed_scale` in (0, 1] (velocity times s,
   * acceleration times s^2). Throws std::invalid_argument for an empty path, waypoints of
   * the wrong size or a scale out of range.
   */
  static Trajectory FromPath(const JointSpace& space, const std::vector<std::vector<double>>& path,
                             double speed_scale = 1.0);

  double duration_s() const { return times_.empty() ? 0.0 : times_.back(); }
  const std::vector<std::vector<double>>& waypoints() const { return waypoints_; }
  /** Time at which each waypoint is reached (first is 0). */
  const std::vector<double>& waypoint_times_s() const { return times_; }
  /** Positions and velocities at time t, clamped to [0, duration]. */
  TrajectoryPoint Sample(double time_s) const;
  /** Samples every dt_s (> 0) from 0, with the final point at duration_s(). */
  std::vector<TrajectoryPoint> SampleUniform(double dt_s) const;

 private:
  /** Profile of one segment on s: peak rate sdot_peak, acceleration sddot, ramp time. */
  struct Segment {
    double duration_s = 0, sdot_peak = 0, sddot = 0, ramp_s = 0;
  };
  std::vector<std::vector<double>> waypoints_;
  std::vector<double> times_;
  std::vector<Segment> segments_;
};

}  // namespace tandem::planning

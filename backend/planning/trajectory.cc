#include "planning/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tandem::planning {

Trajectory Trajectory::FromPath(const JointSpace& space,
                                const std::vector<std::vector<double>>& path, double speed_scale) {
  space.Validate();
  if (path.empty()) throw std::invalid_argument("Trajectory::FromPath: the path is empty");
  if (!(speed_scale > 0 && speed_scale <= 1)) {
    throw std::invalid_argument("Trajectory::FromPath: speed_scale = " +
                                std::to_string(speed_scale) + " must be in (0, 1]");
  }
  for (size_t i = 0; i < path.size(); ++i) {
    if (static_cast<int>(path[i].size()) != space.size()) {
      throw std::invalid_argument("Trajectory::FromPath: waypoint " + std::to_string(i) + " has " +
                                  std::to_string(path[i].size()) + " entries, the space " +
                                  std::to_string(space.size()));
    }
  }
  Trajectory t;
  t.waypoints_ = path;
  t.times_.push_back(0.0);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    // The slowest joint bounds the rate along s: |dq_j| sdot <= v_j, |dq_j| sddot <= a_j.
    double sdot_max = std::numeric_limits<double>::infinity(), sddot_max = sdot_max;
    for (int j = 0; j < space.size(); ++j) {
      const double d = std::abs(path[i + 1][j] - path[i][j]);
      if (d == 0) continue;
      sdot_max = std::min(sdot_max, speed_scale * space.max_velocity[j] / d);
      sddot_max = std::min(sddot_max, speed_scale * speed_scale * space.max_acceleration[j] / d);
    }
    Segment seg;
    if (std::isfinite(sdot_max)) {
      // Trapezoid if the cruise rate is reached within s = 1, otherwise a triangle.
      seg.sddot = sddot_max;
      seg.sdot_peak = std::min(sdot_max, std::sqrt(sddot_max));
      seg.ramp_s = seg.sdot_peak / seg.sddot;
      const double cruise_s = (1.0 - seg.sdot_peak * seg.ramp_s) / seg.sdot_peak;
      seg.duration_s = 2 * seg.ramp_s + std::max(0.0, cruise_s);
    }
    t.segments_.push_back(seg);
    t.times_.push_back(t.times_.back() + seg.duration_s);
  }
  return t;
}

TrajectoryPoint Trajectory::Sample(double time_s) const {
  TrajectoryPoint p;
  const double t = std::clamp(time_s, 0.0, duration_s());
  p.time_s = t;
  if (segments_.empty()) {
    p.q = waypoints_.empty() ? std::vector<double>{} : waypoints_.front();
    p.qdot.assign(p.q.size(), 0.0);
    return p;
  }
  // The segment holding t (the last one at the very end).
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const size_t i =
      std::min<size_t>(std::max<ptrdiff_t>(it - times_.begin() - 1, 0), segments_.size() - 1);
  const Segment& seg = segments_[i];
  const double tau = t - times_[i];
  double s = 1, sdot = 0;
  if (seg.duration_s > 0) {
    const double ramp = seg.ramp_s, T = seg.duration_s;
    if (tau < ramp) {
      s = 0.5 * seg.sddot * tau * tau;
      sdot = seg.sddot * tau;
    } else if (tau < T - ramp) {
      s = 0.5 * seg.sdot_peak * ramp + seg.sdot_peak * (tau - ramp);
      sdot = seg.sdot_peak;
    } else {
      const double r = std::max(0.0, T - tau);
      s = 1.0 - 0.5 * seg.sddot * r * r;
      sdot = seg.sddot * r;
    }
  }
  const auto& a = waypoints_[i];
  const auto& b = waypoints_[i + 1];
  p.q.resize(a.size());
  p.qdot.resize(a.size());
  for (size_t j = 0; j < a.size(); ++j) {
    p.q[j] = a[j] + std::clamp(s, 0.0, 1.0) * (b[j] - a[j]);
    p.qdot[j] = sdot * (b[j] - a[j]);
  }
  return p;
}

std::vector<TrajectoryPoint> Trajectory::SampleUniform(double dt_s) const {
  if (!(dt_s > 0)) {
    throw std::invalid_argument("Trajectory::SampleUniform: dt_s = " + std::to_string(dt_s) +
                                " must be > 0");
  }
  std::vector<TrajectoryPoint> out;
  for (double t = 0; t < duration_s(); t += dt_s) out.push_back(Sample(t));
  out.push_back(Sample(duration_s()));
  return out;
}

}  // namespace tandem::planning

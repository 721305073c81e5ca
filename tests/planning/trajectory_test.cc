// Time parameterisation: limits hold, waypoints are reached at rest, the motion stays on the
// straight segments, and the durations match the closed-form trapezoid and triangle.
#include "planning/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::planning {
namespace {

JointSpace TwoJoints() {
  JointSpace s;
  s.names = {"a", "b"};
  s.q_indices = {0, 1};
  s.lower = {-5, -5};
  s.upper = {5, 5};
  s.max_velocity = {1.0, 0.5};
  s.max_acceleration = {2.0, 2.0};
  return s;
}

TEST(TrajectoryTest, TrapezoidAndTriangleDurationsAndLimits) {
  const JointSpace s = TwoJoints();
  // Segment 1: joint b moves 2 rad (a 1 rad): b limits, v 0.5, a 2 -> ramp 0.25 s over
  // 0.0625 rad each end, cruise 1.875 rad / 0.5 = 3.75 s: 4.25 s.
  // Segment 2: a moves 0.1 rad: triangle, t = 2 sqrt(0.1 / 2) = 0.447 s.
  const std::vector<std::vector<double>> path = {{0, 0}, {1, 2}, {1.1, 2}};
  const Trajectory t = Trajectory::FromPath(s, path);
  ASSERT_EQ(t.waypoint_times_s().size(), 3u);
  EXPECT_NEAR(t.waypoint_times_s()[1], 4.25, 1e-9);
  EXPECT_NEAR(t.duration_s() - 4.25, 2 * std::sqrt(0.1 / 2.0), 1e-9);
  const auto samples = t.SampleUniform(0.001);
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& p = samples[i];
    EXPECT_LE(std::abs(p.qdot[0]), 1.0 + 1e-9);
    EXPECT_LE(std::abs(p.qdot[1]), 0.5 + 1e-9);
    if (i > 0) {
      const double dt = p.time_s - samples[i - 1].time_s;
      for (int j = 0; j < 2; ++j) {
        if (dt > 1e-6) {
          EXPECT_LE(std::abs(p.qdot[j] - samples[i - 1].qdot[j]) / dt, 2.0 + 1e-6);
        }
      }
    }
    // On the first segment b = 2 a exactly (the straight line the planner checked).
    if (p.time_s <= 4.25) {
      EXPECT_NEAR(p.q[1], 2 * p.q[0], 1e-12);
    }
  }
  // At rest at every waypoint, and the end is the goal.
  const auto mid = t.Sample(4.25);
  EXPECT_NEAR(mid.q[0], 1, 1e-12);
  EXPECT_NEAR(mid.qdot[0], 0, 1e-12);
  const auto end = t.Sample(100);
  EXPECT_DOUBLE_EQ(end.q[0], 1.1);
  EXPECT_DOUBLE_EQ(end.q[1], 2.0);
  EXPECT_DOUBLE_EQ(end.time_s, t.duration_s());
}

TEST(TrajectoryTest, SpeedScaleAndBadInput) {
  const JointSpace s = TwoJoints();
  const std::vector<std::vector<double>> path = {{0, 0}, {1, 0}};
  const double full = Trajectory::FromPath(s, path).duration_s();
  // Both velocity and acceleration scale: the duration scales by 1 / scale.
  EXPECT_NEAR(Trajectory::FromPath(s, path, 0.5).duration_s(), 2 * full, 1e-9);
  EXPECT_DOUBLE_EQ(Trajectory::FromPath(s, {{0, 0}}).duration_s(), 0.0);
  EXPECT_THROW(Trajectory::FromPath(s, {}), std::invalid_argument);
  EXPECT_THROW(Trajectory::FromPath(s, {{0, 0}, {1}}), std::invalid_argument);
  EXPECT_THROW(Trajectory::FromPath(s, path, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::planning

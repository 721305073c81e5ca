#pragma once
/**
 * @file The robot interface (ARCHITECTURE.md, "Data flow"): what task code may know of the
 * robot and do with it. In come the robot's own sensors (joint encoders with the base's
 * odometry as its planar joints, the wrist F/T sensor, the fingers' grip force); out go
 * joint targets and the gripper command. The simulator implements it (sim::SimWorld), and a
 * real robot's driver can (the ROS 1 bridge). Nothing here reaches the world beyond the
 * robot: where objects are is the world model's business, and the truth of a simulation is
 * the judge's (sim/outcome_judge.h).
 */

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tandem::scene {

/** A wrench in the wrist F/T frame: force on the gripper from contacts, torque about the frame
 * origin. */
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();
};

/** The robot as its controller sees it: sensors in, commands out. Not thread-safe. */
class RobotInterface {
 public:
  virtual ~RobotInterface() = default;

  /**
   * Joint positions (robot model order) the robot reaches by the end of the next Step(),
   * moving linearly from where it is; the finger joint is left to the gripper command.
   */
  virtual void SetJointTargets(const std::vector<double>& q) = 0;
  /** Gripper opening (finger joint position, m), clamped to its limits. */
  virtual void SetGripperTarget(double finger_position_m) = 0;
  /** Commands that changed a target so far (a test checks none follows an e-stop). */
  virtual uint64_t command_count() const = 0;
  /** Lets one control period of duration_s pass (the simulator steps its physics). */
  virtual void Step(double duration_s) = 0;
  /** The robot's clock, s. */
  virtual double time_s() const = 0;

  /** Joint encoders (model order), the base's odometry as its planar joints, fingers as they are.
   */
  virtual const std::vector<double>& joint_positions() const = 0;
  /** The wrist F/T sensor, over the last Step(); no gravity of its own. */
  virtual Wrench WristWrench() const = 0;
  /** Each finger's grip force (the gripper's force sensing), over the last Step(), N. */
  virtual double left_finger_force_N() const = 0;
  virtual double right_finger_force_N() const = 0;
};

}  // namespace tandem::scene

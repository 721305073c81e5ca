#pragma once
/** @file The physics world: table and objects as rigid bodies, the robot kinematic (Bullet). */

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scene/robot_interface.h"
#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::sim {

/** Parameters of a SimWorld; defaults suit the household objects and tandem_mm's gripper. */
struct SimParams {
  /** Fixed physics step, s (> 0). Step() advances in whole steps of this size. */
  double time_step_s = 1.0 / 240.0;
  /** Sequential-impulse solver iterations per step (>= 1). */
  int solver_iterations = 30;
  /**
   * Friction along two directions at each contact point, not only along the sliding one
   * (Bullet's default): without it an object squeezed between the fingers creeps out of
   * the grasp sideways, and whether it does depends on the order the solver visits contacts.
   */
  bool two_friction_directions = true;
  /** Coulomb friction coefficients (Bullet multiplies the two bodies' values). */
  double object_friction = 0.9;
  double table_friction = 0.7;
  double finger_friction = 1.2;
  /**
   * Rolling (and spinning) friction of objects, m, so that round ones do not roll forever;
   * with two friction directions, 0.002 left the standing soup can jittering (~1 cm/s) in
   * some solver orders, never settling.
   */
  double object_rolling_friction = 0.005;
  /** Convex pieces per object: the mesh cut into this many horizontal slabs (>= 1). */
  int object_slabs = 8;
  /**
   * Angular sectors each slab of an open vessel (cup, bowl, glass, saucer) is cut into, so
   * that its wall is a ring of thin pieces the fingers can pinch inside its rim
   * (internal::SectorSlabHulls); closed objects keep one hull per slab. At least
   * object_sectors (>= 1), more where a sector's chord would sag more than
   * object_sector_sag_m inside the wall (R (1 - cos(pi / sectors)), R the vessel's radius).
   */
  int object_sectors = 8;
  double object_sector_sag_m = 0.0015;
  /** Collision margin of object hulls, m (Bullet's default 4 cm is too much for a glass). */
  double object_margin_m = 0.001;
  /** Finger joint (prismatic) the gripper command drives; its mimic follows. */
  std::string finger_joint = "gripper_left_finger_joint";
  /** Links whose contacts load the wrist sensor and count as "in the gripper". */
  std::string wrist_ft_link = "wrist_ft_frame";
  std::string left_finger_link = "gripper_left_finger_link";
  std::string right_finger_link = "gripper_right_finger_link";
  /** Contact stiffness and damping of the finger pads (rubber), N/m and N s/m (> 0). */
  double finger_pad_stiffness_N_per_m = 20000.0;
  double finger_pad_damping_Ns_per_m = 30.0;
  /** Finger speed, m/s (> 0). */
  double finger_speed_mps = 0.05;
  /** Closing stops when each finger pushes with at least this normal force, N (> 0). */
  double grip_force_limit_N = 15.0;
  /** Settle(): objects at rest below these speeds (m/s, rad/s) for settle_rest_steps steps. */
  double settle_linear_mps = 0.005;
  double settle_angular_radps = 0.05;
  int settle_rest_steps = 24;
  /**
   * Sleeping: an object whose speeds stay below sleep_linear_mps and sleep_angular_radps
   * (> 0) for sleep_after_s (> 0) is put to sleep, so that Bullet skips it, and its pairs
   * with static or sleeping bodies, until something awake reaches it (a robot link near it
   * wakes it every step). Bullet's own rule is 0.8 m/s and 1 rad/s for 2 s; sleep_after_s
   * >= 2 leaves it to that rule.
   */
  double sleep_linear_mps = 0.01;
  double sleep_angular_radps = 0.1;
  double sleep_after_s = 0.25;
  /**
   * Bodies share a simulation island (solved together, asleep only together) when they
   * have contact points; false: Bullet's rule, overlapping broadphase boxes (2 cm apart
   * counts), which keeps a row of neighbours on the table awake while one of them moves.
   */
  bool contact_islands = true;
  /**
   * The floor as a box of the scene's floor size under z = 0: a finite bounding box, which
   * the broadphase never pairs with the objects on the table; false: an infinite plane,
   * which pairs with every object and tests each of its hulls every step.
   */
  bool floor_box = true;
  /** Table legs' side, m (as render::DrawListOptions). */
  double table_leg_width_m = 0.05;
  /**
   * The gripper (the F/T link and below) against static bodies (table, bin, floor): the
   * kinematic robot would pass through them without a force, so each gripper link that
   * penetrates one is pushed back with stiffness * its deepest penetration along that
   * point's normal (a spring contact, as a soft table cover; the depth counts from the
   * link hull's 1 mm collision margin, as Bullet's contacts do). That force loads the wrist sensor
   * (WristWrench) and is reported by support_force_N(); it does not stop the motion. N/m (> 0).
   */
  double support_stiffness_N_per_m = 5000.0;
};

/** The wrist F/T sensor's reading (scene/robot_interface.h). */
using Wrench = scene::Wrench;

/** A contact of a robot link with a scene body ("table", "floor" or an object's name). */
struct RobotContact {
  std::string link;
  std::string body;
  /** Normal force over the last Step(), N (average over its physics steps). */
  double normal_force_N = 0;
};

/**
 * A Bullet dynamics world built from a scene: the table (a static top and four legs), the floor
 * (a plane at z = 0), the bin when the scene has one (Scene::bin: a static floor and four
 * walls, body name "bin"), each object a dynamic body (a compound of convex slab hulls of its mesh,
 * its mass from the scene, its center of mass at the mesh's bounding-box center), and the
 * robot's links as kinematic bodies (convex hulls of their collision geometry) that follow the
 * commanded joint positions. The fingers are kinematic too: they move toward the gripper
 * command at finger_speed_mps and stop closing once both push with grip_force_limit_N, which
 * is the force limit; friction then holds the object. It is the simulated robot interface
 * (scene::RobotInterface); its questions about objects are the judge's (sim/outcome_judge.h).
 * Not thread-safe; the robot model must outlive it.
 */
class SimWorld final : public scene::RobotInterface {
 public:
  /** Throws std::invalid_argument for q of the wrong size, a bad parameter or missing links. */
  SimWorld(const scene::Scene& scene, const scene::RobotModel& robot, const std::vector<double>& q,
           const SimParams& params = {});
  ~SimWorld() override;
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /**
   * Joint positions (model order) the robot reaches at the end of the next Step(), moving
   * linearly from where it is; the finger joint is left to the gripper command.
   */
  void SetJointTargets(const std::vector<double>& q) override;
  /** Gripper opening (finger joint position, m), clamped to its limits. */
  void SetGripperTarget(double finger_position_m) override;
  /**
   * Commands that changed a target so far (SetJointTargets with other positions,
   * SetGripperTarget with another opening). Any thread may read it: a test checks that no
   * command reaches the robot after an e-stop.
   */
  uint64_t command_count() const override;
  /** Advances by round(duration_s / time_step_s) (at least one) fixed physics steps. */
  void Step(double duration_s) override;
  /** Steps until every object is at rest (see SimParams) or max_s; returns the time taken, s. */
  double Settle(double max_s = 3.0);

  double time_s() const override;
  /** Current robot positions, the fingers as they are (blocked or not). */
  const std::vector<double>& joint_positions() const override;
  /** Writes the object poses into `scene` (the renderer then draws the physics state). */
  void ApplyToScene(scene::Scene& scene) const;

  /**
   * Contact wrench on the gripper in the wrist F/T frame, averaged over the last Step():
   * contacts with objects and the support springs of static bodies; no gravity of its own.
   */
  Wrench WristWrench() const override;
  /** Normal force of each finger on whatever it touches, over the last Step(), N. */
  double left_finger_force_N() const override;
  double right_finger_force_N() const override;
  /**
   * Normal force with which the gripper presses static bodies (table top, bin, floor), and
   * each finger's share, averaged over the last Step(), N (SimParams::support_stiffness_N_per_m).
   */
  double support_force_N() const;
  double left_finger_support_N() const;
  double right_finger_support_N() const;
  /** Every robot-scene contact of the last physics step. */
  std::vector<RobotContact> RobotContacts() const;

  /** True if object i touches robot link `link` now. */
  bool ObjectTouchesLink(int i, const std::string& link) const;
  /** Object i at least lift_m above the table top and touched by both fingers (paper 000). */
  bool ObjectLifted(int i, double lift_m = 0.05) const;
  /** Object i's up axis tilted more than max_tilt_rad (45 deg) from the world's z. */
  bool ObjectToppled(int i, double max_tilt_rad = 0.7853981633974483) const;
  /** Object i below the table top by more than 5 cm (fell off, on the floor or falling). */
  bool ObjectFellOffTable(int i) const;
  /**
   * Puts object i at X_WO (mesh frame O in the world) at rest, awake: an experiment resets an
   * object to the same pose before each trial.
   */
  void SetObjectPose(int i, const Eigen::Isometry3d& X_WO);

 private:
  /** Object poses X_WO (Scene::objects order), from the physics state: the simulator's truth,
   * read through sim/ground_truth.h (TrueObjectPoses) only. */
  std::vector<Eigen::Isometry3d> ObjectPoses() const;
  friend std::vector<Eigen::Isometry3d> TrueObjectPoses(const SimWorld& world);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::sim

#pragma once
/**
 * @file The outcome judge (issue 12): what physics says happened, in the simulator's truth.
 * Task code holds one to score its outcomes (which object it lifted, whether it was placed,
 * what the robot touched) and to write them into its reports, never to decide what to do:
 * every decision comes from the robot interface (scene/robot_interface.h) and the planning
 * world. A real robot has no judge; its outcomes then carry what the sensors said.
 */

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "scene/world.h"
#include "sim/sim_world.h"

namespace tandem::sim {

/** Physics' verdicts on a SimWorld built from `scene` (both must outlive it). */
class OutcomeJudge {
 public:
  OutcomeJudge(const SimWorld& world, const scene::Scene& scene);

  int object_count() const;
  /** Scene object i's name (the truth's label). */
  const std::string& ObjectName(int i) const;
  /** The object whose frame origin lies nearest p_W, within max_m; -1 when none does. */
  int ObjectNear(const Eigen::Vector3d& p_W, double max_m) const;
  /** Where each object's frame origin is now (Scene::objects order), world, m. */
  std::vector<Eigen::Vector3d> ObjectPositions() const;
  /** Object i's frame origin above the table top, m. */
  double HeightAboveTable(int i) const;
  /** Object i's frame origin inside the scene's bin (false without one). */
  bool InBin(int i) const;
  bool has_bin() const;
  /** SimWorld's verdicts (see there). */
  bool ObjectLifted(int i, double lift_m = 0.05) const;
  bool ObjectToppled(int i) const;
  bool ObjectFellOffTable(int i) const;
  bool ObjectTouchesLink(int i, const std::string& link) const;
  /** Every robot-scene contact of the last physics step, with the bodies' names. */
  std::vector<RobotContact> RobotContacts() const;
  /** Force with which the gripper presses static bodies (table, bin, floor), N. */
  double support_force_N() const;

 private:
  const SimWorld* world_;
  const scene::Scene* scene_;
};

/** The scene object whose frame origin lies nearest p_W, within max_m; -1 when none does. */
int ObjectNear(const SimWorld& world, const Eigen::Vector3d& p_W, double max_m);

}  // namespace tandem::sim

#include "sim/sim_world.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "common/check.h"
#include "scene/kinematics.h"
#include "sim/internal_bullet_shapes.h"
#include "sim/internal_sim_world.h"

namespace tandem::sim {

using internal::DemandPositive;
using internal::kBin;
using internal::kFloor;
using internal::kLink;
using internal::kObject;
using internal::kTable;
using internal::kTouchDistance_m;
using internal::LinkOrThrow;

void SimWorld::Impl::PoseRobot(bool teleport) {
  const auto X_WL = scene::ForwardKinematics(*robot, q, X_WB);
  for (size_t l = 0; l < link_bodies.size(); ++l) {
    if (!link_bodies[l]) continue;
    const btTransform X = internal::ToBt(X_WL[l]);
    link_bodies[l]->getMotionState()->setWorldTransform(X);
    if (teleport) {
      link_bodies[l]->setWorldTransform(X);
      link_bodies[l]->setInterpolationWorldTransform(X);
    }
  }
}

void SimWorld::Impl::UpdateFinger(double h) {
  if (finger_q < 0) return;
  double& f = q[finger_q];
  const bool closing = finger_target < f;
  const double limit = p.grip_force_limit_N;
  // Stop closing once both fingers press with the limit (or one with three times it: a
  // finger against the table must not push through it).
  const bool blocked = closing && ((step_left_N >= limit && step_right_N >= limit) ||
                                   std::max(step_left_N, step_right_N) >= 3 * limit);
  if (blocked) return;
  const double step = p.finger_speed_mps * h;
  f = closing ? std::max(finger_target, f - step) : std::min(finger_target, f + step);
}

void SimWorld::Impl::Measure(double h) {
  step_left_N = step_right_N = 0;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    for (int side = 0; side < 2; ++side) {
      const btCollisionObject* self = side == 0 ? man->getBody0() : man->getBody1();
      if (self->getUserIndex() != kLink) continue;
      const int link = self->getUserIndex2();
      for (int c = 0; c < man->getNumContacts(); ++c) {
        const btManifoldPoint& pt = man->getContactPoint(c);
        const double normal_N = pt.getAppliedImpulse() / h;
        if (link == left_link) step_left_N += normal_N;
        if (link == right_link) step_right_N += normal_N;
        if (!in_gripper[link]) continue;
        // The normal on B points at A; impulses push A along it and B against it.
        const btVector3 impulse = pt.m_normalWorldOnB * pt.getAppliedImpulse() +
                                  pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                  pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
        const Eigen::Vector3d F_W = (side == 0 ? 1.0 : -1.0) * internal::FromBt(impulse) / h;
        const Eigen::Vector3d p_W =
            internal::FromBt(side == 0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
        wrench.force_N += F_W;
        wrench.torque_Nm += p_W.cross(F_W);  // about the world origin; moved to the frame later
      }
    }
  }
}

void SimWorld::Impl::PhysicsStep() {
  const double h = p.time_step_s;
  UpdateFinger(h);
  PoseRobot(false);
  world.stepSimulation(btScalar(h), 0);
  Sleep();
  time += h;
  ++physics_steps;
  Measure(h);
  MeasureSupport();
  left_N += step_left_N;
  right_N += step_right_N;
}

void SimWorld::Impl::Sleep() {
  // Bullet sleeps a body after gDeactivationTime (2 s, a global) below its thresholds; one
  // that has been below them for sleep_after_s asks to sleep now. Its island decides: it
  // sleeps only if nothing in its island is awake, and a robot link near it wakes it again.
  if (p.sleep_after_s >= gDeactivationTime) return;
  for (const auto& o : objects) {
    if (o.body->getActivationState() == ACTIVE_TAG &&
        o.body->getDeactivationTime() >= p.sleep_after_s) {
      o.body->setActivationState(WANTS_DEACTIVATION);
    }
  }
}

std::string SimWorld::Impl::BodyName(const btCollisionObject* o) const {
  switch (o->getUserIndex()) {
    case kFloor:
      return "floor";
    case kTable:
      return "table";
    case kBin:
      return "bin";
    case kObject:
      return object_names[o->getUserIndex2()];
    default:
      return robot->links()[o->getUserIndex2()].name;
  }
}

bool SimWorld::Impl::Touches(const btCollisionObject* a, const btCollisionObject* b) const {
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
    const bool pair = (man->getBody0() == a && man->getBody1() == b) ||
                      (man->getBody0() == b && man->getBody1() == a);
    if (!pair) continue;
    for (int c = 0; c < man->getNumContacts(); ++c) {
      if (man->getContactPoint(c).getDistance() < kTouchDistance_m) return true;
    }
  }
  return false;
}

SimWorld::SimWorld(const scene::Scene& scene, const scene::RobotModel& robot,
                   const std::vector<double>& q, const SimParams& params)
    : impl_(std::make_unique<Impl>()) {
  DemandPositive(params.time_step_s, "time_step_s");
  DemandPositive(params.finger_speed_mps, "finger_speed_mps");
  DemandPositive(params.grip_force_limit_N, "grip_force_limit_N");
  DemandPositive(params.object_margin_m, "object_margin_m");
  DemandPositive(params.object_sector_sag_m, "object_sector_sag_m");
  DemandPositive(params.sleep_linear_mps, "sleep_linear_mps");
  DemandPositive(params.sleep_angular_radps, "sleep_angular_radps");
  DemandPositive(params.sleep_after_s, "sleep_after_s");
  DemandPositive(params.support_stiffness_N_per_m, "support_stiffness_N_per_m");
  if (params.solver_iterations < 1 || params.object_slabs < 1 || params.object_sectors < 1) {
    throw std::invalid_argument(
        "SimParams: solver_iterations = " + std::to_string(params.solver_iterations) +
        ", object_slabs = " + std::to_string(params.object_slabs) +
        " and object_sectors = " + std::to_string(params.object_sectors) + " must be >= 1");
  }
  if (static_cast<int>(q.size()) != robot.num_positions()) {
    throw std::invalid_argument("SimWorld: q has " + std::to_string(q.size()) +
                                " entries, robot '" + robot.name() + "' " +
                                std::to_string(robot.num_positions()));
  }
  Impl& m = *impl_;
  m.robot = &robot;
  m.p = params;
  m.X_WB = scene.robot.X_WB;
  m.q = m.q_from = m.q_to = q;
  m.left_link = LinkOrThrow(robot, params.left_finger_link, "left_finger_link");
  m.right_link = LinkOrThrow(robot, params.right_finger_link, "right_finger_link");
  const int ft = LinkOrThrow(robot, params.wrist_ft_link, "wrist_ft_link");
  m.in_gripper.assign(robot.links().size(), false);
  m.in_gripper[ft] = true;
  for (const auto& joint : robot.joints()) {  // topological order: parents first
    if (m.in_gripper[joint.parent_link]) m.in_gripper[joint.child_link] = true;
  }
  if (const auto j = robot.FindJoint(params.finger_joint); j && robot.joints()[*j].q_index >= 0) {
    m.finger_q = robot.joints()[*j].q_index;
    m.finger_lower = robot.joints()[*j].lower;
    m.finger_upper = robot.joints()[*j].upper;
    m.finger_target = q[m.finger_q];
  }
  m.world.setGravity(btVector3(0, 0, btScalar(-9.81)));
  m.world.getSolverInfo().m_numIterations = params.solver_iterations;
  if (params.two_friction_directions) {
    m.world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  }
  if (params.contact_islands) m.world.UseContactIslands();
  m.AddFloorAndTable(scene);
  if (scene.bin) m.AddBin(*scene.bin);
  m.AddObjects(scene);
  m.AddRobot();
  m.PoseRobot(true);
}

SimWorld::~SimWorld() {
  for (auto& b : impl_->rigid_bodies) impl_->world.removeRigidBody(b.get());
}

void SimWorld::SetJointTargets(const std::vector<double>& q) {
  Impl& m = *impl_;
  if (q.size() != m.q.size()) {
    throw std::invalid_argument("SimWorld::SetJointTargets: q has " + std::to_string(q.size()) +
                                " entries, robot " + std::to_string(m.q.size()));
  }
  if (q != m.q_to) m.commands.fetch_add(1, std::memory_order_relaxed);
  m.q_to = q;
}

uint64_t SimWorld::command_count() const { return impl_->commands.load(std::memory_order_relaxed); }

void SimWorld::SetGripperTarget(double finger_position_m) {
  Impl& m = *impl_;
  const double target = std::clamp(finger_position_m, m.finger_lower, m.finger_upper);
  if (target != m.finger_target) m.commands.fetch_add(1, std::memory_order_relaxed);
  m.finger_target = target;
}

void SimWorld::Step(double duration_s) {
  Impl& m = *impl_;
  const int n = std::max(1, static_cast<int>(std::lround(duration_s / m.p.time_step_s)));
  m.q_from = m.q;
  m.wrench = Wrench{};
  m.left_N = m.right_N = 0;
  m.support_N = m.left_support_N = m.right_support_N = 0;
  for (int k = 1; k <= n; ++k) {
    const double a = static_cast<double>(k) / n;
    for (size_t i = 0; i < m.q.size(); ++i) {
      if (static_cast<int>(i) == m.finger_q) continue;
      m.q[i] = m.q_from[i] + a * (m.q_to[i] - m.q_from[i]);
    }
    m.PhysicsStep();
  }
  // Averages over the Step, the torque moved from the world origin to the F/T frame.
  const auto X_WF = scene::LinkPose(*m.robot, m.q, m.p.wrist_ft_link, m.X_WB);
  const Eigen::Vector3d F_W = m.wrench.force_N / n;
  const Eigen::Vector3d T_W = m.wrench.torque_Nm / n - X_WF.translation().cross(F_W);
  m.wrench.force_N = X_WF.linear().transpose() * F_W;
  m.wrench.torque_Nm = X_WF.linear().transpose() * T_W;
  m.left_N /= n;
  m.right_N /= n;
  m.support_N /= n;
  m.left_support_N /= n;
  m.right_support_N /= n;
}

double SimWorld::Settle(double max_s) {
  Impl& m = *impl_;
  const double t0 = m.time;
  int rest = 0;
  while (m.time - t0 < max_s && rest < m.p.settle_rest_steps) {
    Step(m.p.time_step_s);
    bool still = true;
    for (const auto& o : m.objects) {
      still = still && (!o.body->isActive() ||
                        (o.body->getLinearVelocity().length() < m.p.settle_linear_mps &&
                         o.body->getAngularVelocity().length() < m.p.settle_angular_radps));
    }
    rest = still ? rest + 1 : 0;
  }
  return m.time - t0;
}

double SimWorld::time_s() const { return impl_->time; }
const std::vector<double>& SimWorld::joint_positions() const { return impl_->q; }

std::vector<Eigen::Isometry3d> SimWorld::ObjectPoses() const {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& o : impl_->objects) {
    btTransform X;
    o.body->getMotionState()->getWorldTransform(X);
    out.push_back(internal::FromBt(X) * o.X_CO);
  }
  return out;
}

void SimWorld::ApplyToScene(scene::Scene& scene) const {
  const auto poses = ObjectPoses();
  if (scene.objects.size() != poses.size()) {
    throw std::invalid_argument("SimWorld::ApplyToScene: the scene has " +
                                std::to_string(scene.objects.size()) + " objects, the world " +
                                std::to_string(poses.size()));
  }
  for (size_t i = 0; i < poses.size(); ++i) scene.objects[i].X_WO = poses[i];
}

Wrench SimWorld::WristWrench() const { return impl_->wrench; }
double SimWorld::left_finger_force_N() const { return impl_->left_N; }
double SimWorld::right_finger_force_N() const { return impl_->right_N; }
double SimWorld::support_force_N() const { return impl_->support_N; }
double SimWorld::left_finger_support_N() const { return impl_->left_support_N; }
double SimWorld::right_finger_support_N() const { return impl_->right_support_N; }

std::vector<RobotContact> SimWorld::RobotContacts() const {
  const Impl& m = *impl_;
  std::vector<RobotContact> out;
  for (int i = 0; i < m.dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* man = m.dispatcher.getManifoldByIndexInternal(i);
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    if (a->getUserIndex() != kLink) std::swap(a, b);
    if (a->getUserIndex() != kLink || b->getUserIndex() == kLink) continue;
    double force = 0;
    bool touching = false;
    for (int c = 0; c < man->getNumContacts(); ++c) {
      touching |= man->getContactPoint(c).getDistance() < kTouchDistance_m;
      force += man->getContactPoint(c).getAppliedImpulse() / m.p.time_step_s;
    }
    if (touching) out.push_back({m.BodyName(a), m.BodyName(b), force});
  }
  return out;
}

bool SimWorld::ObjectTouchesLink(int i, const std::string& link) const {
  const Impl& m = *impl_;
  TANDEM_DEMAND(i >= 0 && i < static_cast<int>(m.objects.size()));
  const auto l = m.robot->FindLink(link);
  if (!l) throw std::invalid_argument("SimWorld: robot has no link '" + link + "'");
  return m.link_bodies[*l] && m.Touches(m.objects[i].body, m.link_bodies[*l]);
}

bool SimWorld::ObjectLifted(int i, double lift_m) const {
  const Impl& m = *impl_;
  TANDEM_DEMAND(i >= 0 && i < static_cast<int>(m.objects.size()));
  const double z = ObjectPoses()[i].translation().z();
  return z > m.table_top_z + lift_m && m.Touches(m.objects[i].body, m.link_bodies[m.left_link]) &&
         m.Touches(m.objects[i].body, m.link_bodies[m.right_link]);
}

bool SimWorld::ObjectToppled(int i, double max_tilt_rad) const {
  TANDEM_DEMAND(i >= 0 && i < static_cast<int>(impl_->objects.size()));
  const Eigen::Vector3d up = ObjectPoses()[i].linear().col(2);
  return std::acos(std::clamp(up.z(), -1.0, 1.0)) > max_tilt_rad;
}

bool SimWorld::ObjectFellOffTable(int i) const {
  TANDEM_DEMAND(i >= 0 && i < static_cast<int>(impl_->objects.size()));
  return ObjectPoses()[i].translation().z() < impl_->table_top_z - 0.05;
}

void SimWorld::SetObjectPose(int i, const Eigen::Isometry3d& X_WO) {
  Impl& m = *impl_;
  TANDEM_DEMAND(i >= 0 && i < static_cast<int>(m.objects.size()));
  btRigidBody* body = m.objects[i].body;
  const btTransform X = internal::ToBt(X_WO * m.objects[i].X_CO.inverse());
  body->setWorldTransform(X);
  body->setInterpolationWorldTransform(X);
  body->getMotionState()->setWorldTransform(X);
  body->setLinearVelocity(btVector3(0, 0, 0));
  body->setAngularVelocity(btVector3(0, 0, 0));
  body->setInterpolationLinearVelocity(btVector3(0, 0, 0));
  body->setInterpolationAngularVelocity(btVector3(0, 0, 0));
  body->clearForces();
  body->activate(true);
  m.world.updateSingleAabb(body);
}

}  // namespace tandem::sim

#include "sim/sim_world.h"

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "common/check.h"
#include "scene/kinematics.h"
#include "sim/internal_bullet_shapes.h"

namespace tandem::sim {
namespace {

/** What a Bullet body is, in its user index; the user index 2 holds the object or link. */
enum BodyKind { kFloor = 0, kTable = 1, kObject = 2, kLink = 3, kBin = 4 };

/** A contact point closer than this counts as touching, m. */
constexpr double kTouchDistance_m = 0.002;

void DemandPositive(double value, const char* field) {
  if (!(value > 0)) {
    throw std::invalid_argument(std::string("SimParams.") + field + " = " + std::to_string(value) +
                                " must be > 0");
  }
}

int LinkOrThrow(const scene::RobotModel& robot, const std::string& name, const char* field) {
  const auto l = robot.FindLink(name);
  if (!l) {
    throw std::invalid_argument(std::string("SimParams.") + field + ": robot '" + robot.name() +
                                "' has no link '" + name + "'");
  }
  return *l;
}

/**
 * Islands from contacts. Bullet unites two bodies into one island (solved in one group,
 * asleep only together) when their broadphase boxes overlap, which its 2 cm contact
 * threshold makes true for neighbours on the table that do not touch, so that one object in
 * the hand keeps the whole row awake. Here two bodies share an island only when a manifold
 * between them holds a contact point (Bullet adds those within the contact threshold, so
 * before the bodies touch). Static and kinematic bodies never merge islands, as in Bullet.
 */
class ContactIslandManager : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher* dispatcher) override {
    // Tags numbered as the base class numbers them (its static-island optimisation).
    btCollisionObjectArray& objects = world->getCollisionObjectArray();
    int index = 0;
    for (int i = 0; i < objects.size(); ++i) {
      btCollisionObject* o = objects[i];
      if (!o->isStaticOrKinematicObject()) o->setIslandTag(index++);
      o->setCompanionId(-1);
      o->setHitFraction(btScalar(1));
    }
    initUnionFind(index);
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
      const btCollisionObject* a = m->getBody0();
      const btCollisionObject* b = m->getBody1();
      if (m->getNumContacts() > 0 && a->mergesSimulationIslands() && b->mergesSimulationIslands()) {
        getUnionFind().unite(a->getIslandTag(), b->getIslandTag());
      }
    }
  }
};

/** A btDiscreteDynamicsWorld whose island manager can be swapped for ContactIslandManager. */
class DynamicsWorld : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  void UseContactIslands() {
    // The base class owns its island manager and destroys it through the virtual destructor.
    m_islandManager->~btSimulationIslandManager();
    btAlignedFree(m_islandManager);
    void* memory = btAlignedAlloc(sizeof(ContactIslandManager), 16);
    m_islandManager = new (memory) ContactIslandManager();
  }
};

/**
 * The spring contact of one kinematic link with one static body: the link is pushed out
 * along the normal of its deepest point with stiffness * that depth, applied at the centroid
 * of its penetrating points (SimParams::support_stiffness_N_per_m). The deepest point, not
 * the sum over points, so the force does not depend on how many points Bullet reports for a
 * face resting on a face.
 */
struct SupportSpring : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* link = nullptr;
  double depth = 0;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  // out of the static body, on the link
  Eigen::Vector3d sum_p_W = Eigen::Vector3d::Zero();
  int points = 0;

  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    const double d = -cp.getDistance();
    if (d <= 0) return 0;
    // The normal on B points at A.
    const bool link_is_a = a->getCollisionObject() == link;
    sum_p_W += internal::FromBt(link_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
    ++points;
    if (d > depth) {
      depth = d;
      normal_W = (link_is_a ? 1.0 : -1.0) * internal::FromBt(cp.m_normalWorldOnB);
    }
    return 0;
  }
};

}  // namespace

struct SimWorld::Impl {
  const scene::RobotModel* robot = nullptr;
  std::atomic<uint64_t> commands{0};
  SimParams p;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  double table_top_z = 0;

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  DynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> rigid_bodies;

  struct ObjectBody {
    btRigidBody* body = nullptr;
    Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();  // mesh frame O in the body frame C
  };
  std::vector<ObjectBody> objects;
  std::vector<std::string> object_names;
  std::vector<btRigidBody*> link_bodies;  // per link, nullptr without geometry
  std::vector<bool> in_gripper;           // the F/T link and everything below it

  std::vector<double> q, q_from, q_to;
  int finger_q = -1;
  double finger_lower = 0, finger_upper = 0, finger_target = 0;
  int left_link = -1, right_link = -1;
  double time = 0;
  int physics_steps = 0;

  // Per-step measurements, and their averages over the last Step().
  double step_left_N = 0, step_right_N = 0;
  Wrench wrench;
  double left_N = 0, right_N = 0;
  double support_N = 0, left_support_N = 0, right_support_N = 0;
  /** Static bodies the gripper's support springs act against (table, bin, floor). */
  std::vector<btRigidBody*> supports;

  btRigidBody* AddBody(std::unique_ptr<btCollisionShape> shape, double mass, const btTransform& X_W,
                       int kind, int index, double friction) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(btScalar(mass), inertia);
    auto state = std::make_unique<btDefaultMotionState>(X_W);
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), state.get(), shape.get(),
                                                  inertia);
    info.m_friction = btScalar(friction);
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(kind);
    body->setUserIndex2(index);
    world.addRigidBody(body.get());
    btRigidBody* raw = body.get();
    shapes.push_back(std::move(shape));
    motion_states.push_back(std::move(state));
    rigid_bodies.push_back(std::move(body));
    return raw;
  }

  void AddFloorAndTable(const scene::Scene& scene);
  void AddBin(const scene::Bin& bin);
  void MeasureSupport();
  void AddObjects(const scene::Scene& scene);
  void AddRobot();
  void PoseRobot(bool teleport);
  void UpdateFinger(double h);
  void Measure(double h);
  void PhysicsStep();
  void Sleep();
  std::string BodyName(const btCollisionObject* o) const;
  bool Touches(const btCollisionObject* a, const btCollisionObject* b) const;
};

void SimWorld::Impl::AddFloorAndTable(const scene::Scene& scene) {
  if (p.floor_box) {
    const double half = 0.5 * scene.floor_size_m, depth = 0.1;
    auto box = std::make_unique<btBoxShape>(internal::ToBt(Eigen::Vector3d(half, half, depth)));
    box->setMargin(btScalar(0.001));
    supports.push_back(AddBody(
        std::move(box), 0, internal::ToBt(Eigen::Isometry3d(Eigen::Translation3d(0, 0, -depth))),
        kFloor, 0, p.table_friction));
  } else {
    AddBody(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0), 0,
            btTransform::getIdentity(), kFloor, 0, p.table_friction);
  }
  const scene::Table& t = scene.table;
  table_top_z = t.X_WT.translation().z();
  auto compound = std::make_unique<btCompoundShape>();
  auto add_box = [&](const Eigen::Vector3d& size, const Eigen::Isometry3d& X_TB) {
    auto box = std::make_unique<btBoxShape>(internal::ToBt(Eigen::Vector3d(0.5 * size)));
    box->setMargin(btScalar(0.001));
    compound->addChildShape(internal::ToBt(X_TB), box.get());
    shapes.push_back(std::move(box));
  };
  add_box({t.size_m.x(), t.size_m.y(), t.thickness_m},
          Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.5 * t.thickness_m)));
  const double w = p.table_leg_width_m, leg = t.height_m - t.thickness_m;
  const double hx = std::max(0.0, 0.5 * t.size_m.x() - w),
               hy = std::max(0.0, 0.5 * t.size_m.y() - w);
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      if (leg <= 0) continue;
      add_box({w, w, leg}, Eigen::Isometry3d(
                               Eigen::Translation3d(sx * hx, sy * hy, -t.thickness_m - 0.5 * leg)));
    }
  }
  supports.push_back(
      AddBody(std::move(compound), 0, internal::ToBt(t.X_WT), kTable, 0, p.table_friction));
}

void SimWorld::Impl::AddBin(const scene::Bin& bin) {
  const Eigen::Vector3d s = bin.size_m;
  const double w = bin.wall_m;
  auto compound = std::make_unique<btCompoundShape>();
  auto add_box = [&](const Eigen::Vector3d& size, const Eigen::Vector3d& center) {
    auto box = std::make_unique<btBoxShape>(internal::ToBt(Eigen::Vector3d(0.5 * size)));
    box->setMargin(btScalar(0.001));
    compound->addChildShape(internal::ToBt(Eigen::Isometry3d(Eigen::Translation3d(center))),
                            box.get());
    shapes.push_back(std::move(box));
  };
  // Frame at the center of the floor's outside bottom, z up, x along the bin's yaw.
  add_box({s.x(), s.y(), w}, {0, 0, 0.5 * w});
  for (const double side : {-1.0, 1.0}) {
    add_box({w, s.y(), s.z()}, {side * 0.5 * (s.x() - w), 0, 0.5 * s.z()});
    add_box({s.x() - 2 * w, w, s.z()}, {0, side * 0.5 * (s.y() - w), 0.5 * s.z()});
  }
  const Eigen::Isometry3d X_WBin =
      Eigen::Translation3d(bin.p_W) * Eigen::AngleAxisd(bin.yaw_rad, Eigen::Vector3d::UnitZ());
  supports.push_back(
      AddBody(std::move(compound), 0, internal::ToBt(X_WBin), kBin, 0, p.table_friction));
}

void SimWorld::Impl::MeasureSupport() {
  // Kinematic links and static bodies make no contacts in Bullet (both immovable), so the
  // gripper's contacts with them are computed here, per gripper link and static body whose
  // bounding boxes overlap.
  for (size_t l = 0; l < link_bodies.size(); ++l) {
    if (!link_bodies[l] || !in_gripper[l]) continue;
    btVector3 lo, hi;
    link_bodies[l]->getAabb(lo, hi);
    for (btRigidBody* s : supports) {
      btVector3 slo, shi;
      s->getAabb(slo, shi);
      if (!TestAabbAgainstAabb2(lo, hi, slo, shi)) continue;
      SupportSpring spring;
      spring.link = link_bodies[l];
      world.contactPairTest(link_bodies[l], s, spring);
      if (spring.points == 0) continue;
      const double normal_N = p.support_stiffness_N_per_m * spring.depth;
      const Eigen::Vector3d F_W = normal_N * spring.normal_W;
      const Eigen::Vector3d p_W = spring.sum_p_W / spring.points;
      wrench.force_N += F_W;
      wrench.torque_Nm += p_W.cross(F_W);
      support_N += normal_N;
      if (static_cast<int>(l) == left_link) left_support_N += normal_N;
      if (static_cast<int>(l) == right_link) right_support_N += normal_N;
    }
  }
}

void SimWorld::Impl::AddObjects(const scene::Scene& scene) {
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const scene::SceneObject& o = scene.objects[i];
    object_names.push_back(o.name);
    if (!o.mesh || o.mesh->positions.size() < 4) {
      throw std::invalid_argument("SimWorld: objects[" + std::to_string(i) + "] '" + o.name +
                                  "' has no mesh to build a body from");
    }
    // The body frame C sits at the bounding-box center, a stand-in for the center of mass.
    const Eigen::Vector3d p_OC = o.mesh->Bounds().center().cast<double>();
    auto compound = std::make_unique<btCompoundShape>();
    int sectors = 1;
    if (internal::IsOpenVessel(*o.mesh)) {
      const Eigen::Vector3f size = o.mesh->Bounds().sizes();
      const double radius = 0.5 * std::max(size.x(), size.y());
      const double half_angle = std::acos(std::max(-1.0, 1.0 - p.object_sector_sag_m / radius));
      sectors = std::max(p.object_sectors, static_cast<int>(std::ceil(M_PI / half_angle)));
    }
    for (auto& hull : internal::SectorSlabHulls(*o.mesh, p.object_slabs, sectors)) {
      hull->setMargin(btScalar(p.object_margin_m));
      compound->addChildShape(internal::ToBt(Eigen::Isometry3d(Eigen::Translation3d(-p_OC))),
                              hull.get());
      shapes.push_back(std::move(hull));
    }
    ObjectBody ob;
    ob.X_CO = Eigen::Translation3d(-p_OC);
    const double mass = o.mass_kg > 0 ? o.mass_kg : 0.1;
    ob.body =
        AddBody(std::move(compound), mass, internal::ToBt(o.X_WO * Eigen::Translation3d(p_OC)),
                kObject, static_cast<int>(i), p.object_friction);
    ob.body->setRollingFriction(btScalar(p.object_rolling_friction));
    ob.body->setSpinningFriction(btScalar(p.object_rolling_friction));
    ob.body->setSleepingThresholds(btScalar(p.sleep_linear_mps), btScalar(p.sleep_angular_radps));
    objects.push_back(ob);
  }
}

void SimWorld::Impl::AddRobot() {
  const auto& links = robot->links();
  link_bodies.assign(links.size(), nullptr);
  for (size_t l = 0; l < links.size(); ++l) {
    const auto& geoms = links[l].collisions.empty() ? links[l].visuals : links[l].collisions;
    auto compound = std::make_unique<btCompoundShape>();
    for (const auto& g : geoms) {
      if (!g.mesh) continue;
      auto hull = internal::ReducedHull(*g.mesh, Eigen::Isometry3d::Identity());
      if (!hull) continue;
      hull->setMargin(btScalar(0.001));
      compound->addChildShape(internal::ToBt(g.X_LG), hull.get());
      shapes.push_back(std::move(hull));
    }
    if (compound->getNumChildShapes() == 0) continue;
    const bool finger = static_cast<int>(l) == left_link || static_cast<int>(l) == right_link;
    btRigidBody* body = AddBody(std::move(compound), 0, btTransform::getIdentity(), kLink,
                                static_cast<int>(l), finger ? p.finger_friction : 0.5);
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    // Compliant pads: two rigid kinematic fingers squeezing a rigid object is an impossible
    // constraint that Bullet answers with kilonewtons and a popped-out object; a spring
    // contact makes the grip force follow the squeeze (force = stiffness * depth).
    if (finger) {
      body->setContactStiffnessAndDamping(btScalar(p.finger_pad_stiffness_N_per_m),
                                          btScalar(p.finger_pad_damping_Ns_per_m));
    }
    link_bodies[l] = body;
  }
}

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

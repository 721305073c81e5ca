#pragma once
/**
 * @file The state of a SimWorld (its pimpl) and the Bullet helpers it needs, shared by
 * sim_world.cc (stepping, the robot's commands and readings, the judge's queries) and
 * sim_world_build.cc (the floor, table, bin, objects and robot as bodies). Internal: includes
 * Bullet.
 */

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/sim_world.h"

namespace tandem::sim {
namespace internal {

/** What a Bullet body is, in its user index; the user index 2 holds the object or link. */
enum BodyKind { kFloor = 0, kTable = 1, kObject = 2, kLink = 3, kBin = 4 };

/** A contact point closer than this counts as touching, m. */
constexpr double kTouchDistance_m = 0.002;

inline void DemandPositive(double value, const char* field) {
  if (!(value > 0)) {
    throw std::invalid_argument(std::string("SimParams.") + field + " = " + std::to_string(value) +
                                " must be > 0");
  }
}

inline int LinkOrThrow(const scene::RobotModel& robot, const std::string& name, const char* field) {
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

}  // namespace internal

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
  internal::DynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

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

}  // namespace tandem::sim

// SimWorld::Impl's world building: the floor and the table (legs and top), the bin, the
// objects (convex slabs and sectors of their meshes), the support measurement, and the robot's
// links as kinematic bodies.
#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "scene/kinematics.h"
#include "sim/internal_bullet_shapes.h"
#include "sim/internal_sim_world.h"

namespace tandem::sim {

using internal::kBin;
using internal::kFloor;
using internal::kLink;
using internal::kObject;
using internal::kTable;
using internal::SupportSpring;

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
    // A non-physical object (an honesty check: seen, not there) is a static body that
    // collides with nothing.
    const double mass = !o.physical ? 0.0 : o.mass_kg > 0 ? o.mass_kg : 0.1;
    ob.body =
        AddBody(std::move(compound), mass, internal::ToBt(o.X_WO * Eigen::Translation3d(p_OC)),
                kObject, static_cast<int>(i), p.object_friction);
    if (!o.physical) {
      world.removeRigidBody(ob.body);
      world.addRigidBody(ob.body, btBroadphaseProxy::StaticFilter, 0);
    }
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

}  // namespace tandem::sim

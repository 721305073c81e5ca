#include "sim/collision_checker.h"

#include <algorithm>
#include <stdexcept>
#include <tuple>

#include "common/check.h"
#include "scene/body_boxes.h"
#include "scene/kinematics.h"
#include "sim/internal_bullet_shapes.h"
#include "sim/internal_occupancy_field.h"

namespace tandem::sim {
namespace {

/** Keys: robot links 0..L-1, then the floor, the table and each object (L + 2 + i). */
struct Keys {
  int links = 0;
  int floor() const { return links; }
  int table() const { return links + 1; }
  int object(int i) const { return links + 2 + i; }
  int count(int objects) const { return links + 2 + objects; }
};

/** The nearest ancestor of `link` that has geometry, or -1. */
int GeometricAncestor(const scene::RobotModel& robot, int link, const std::vector<bool>& has_geom) {
  int l = link;
  while (true) {
    const int j = robot.links()[l].parent_joint;
    if (j < 0) return -1;
    l = robot.joints()[j].parent_link;
    if (has_geom[l]) return l;
  }
}

}  // namespace

struct CollisionChecker::Impl : public btOverlapFilterCallback {
  struct Body {
    std::string name;
    int key = 0;      // which link or scene body it belongs to (filter matrix index)
    int link = -1;    // robot link (or carrying link of an attached object), -1 for scene
    int object = -1;  // scene object index, -1 otherwise
    Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // in the link frame
    std::unique_ptr<btConvexHullShape> shape;
    std::unique_ptr<btCollisionObject> co;
    bool enabled = true;
  };

  const scene::RobotModel* robot = nullptr;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  CollisionCheckerParams params;
  Keys keys;
  std::vector<std::string> key_names;
  std::vector<char> disabled;  // key x key
  std::vector<char> allowed;   // key x key: contacts the caller allows for now
  std::vector<Body> bodies;
  std::vector<std::vector<int>> object_bodies;  // bodies of each scene object
  std::vector<std::vector<double>> homes;
  std::vector<Eigen::AlignedBox3d> object_box_O;  // each scene object's mesh bounds
  internal::OccupancyField field;                 // SetOccupancy's voxels, as distances
  int occupancy_voxels = 0;
  // The same voxels as Bullet boxes (runs along x), in a world of their own: the exact test
  // of the links that the field's conservative spheres flag.
  btDefaultCollisionConfiguration occ_config;
  btCollisionDispatcher occ_dispatcher{&occ_config};
  btDbvtBroadphase occ_broadphase;
  btCollisionWorld occ_world{&occ_dispatcher, &occ_broadphase, &occ_config};
  std::vector<Body> occ_bodies;
  std::vector<bool> skip_occupancy;  // links touching the occupancy at home
  std::vector<int> link_of;          // scratch of OccupancyHit
  double margin = -1;
  long checks = 0;

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};

  bool IsRobot(int key) const { return key < keys.links; }
  bool Enabled(const btCollisionObject* o) const { return bodies[o->getUserIndex2()].enabled; }
  /** The robot's link boxes and carried objects' boxes (as covering spheres) vs the field. */
  bool OccupancyHit(const std::vector<double>& q, double padding_m, CollisionReport* report);
  bool Disabled(int a, int b) const {
    return disabled[static_cast<size_t>(a) * key_names.size() + b] != 0;
  }
  void Disable(int a, int b) {
    disabled[static_cast<size_t>(a) * key_names.size() + b] = 1;
    disabled[static_cast<size_t>(b) * key_names.size() + a] = 1;
  }

  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    const auto* a = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(p1->m_clientObject);
    const int ka = a->getUserIndex(), kb = b->getUserIndex();
    if (ka == kb || (!IsRobot(ka) && !IsRobot(kb))) return false;
    if (!Enabled(a) || !Enabled(b)) return false;
    return !Disabled(ka, kb) && !allowed[static_cast<size_t>(ka) * key_names.size() + kb];
  }

  void AddBody(Body body, const Eigen::Isometry3d& X_W) {
    body.co = std::make_unique<btCollisionObject>();
    body.co->setCollisionShape(body.shape.get());
    body.co->setWorldTransform(internal::ToBt(X_W));
    body.co->setUserIndex(body.key);
    body.co->setUserIndex2(static_cast<int>(bodies.size()));
    if (body.link < 0) {
      body.co->setCollisionFlags(body.co->getCollisionFlags() |
                                 btCollisionObject::CF_STATIC_OBJECT);
    }
    bodies.push_back(std::move(body));  // added to the world once the filter rules exist
  }

  /** Re-inserts a body so that the broadphase forgets pairs formed under old rules. */
  void Reinsert(Body& body) {
    world.removeCollisionObject(body.co.get());
    body.co->setUserIndex(body.key);
    const int flags = body.co->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT;
    body.co->setCollisionFlags(body.link < 0 ? flags | btCollisionObject::CF_STATIC_OBJECT : flags);
    world.addCollisionObject(body.co.get());
  }

  void AddRobot();
  void AddScene(const scene::Scene& scene);
  void AddObjectBodies(const scene::Scene& scene);
  void DisableAdjacent();
  void DisableAtHome(const std::vector<std::vector<double>>& homes);
  void SetMargin(double m);
  void Pose(const std::vector<double>& q);
  bool Detect(double self_threshold, double scene_threshold, CollisionReport* report);
};

void CollisionChecker::Impl::AddRobot() {
  const auto& links = robot->links();
  keys.links = static_cast<int>(links.size());
  for (int l = 0; l < keys.links; ++l) {
    key_names.push_back(links[l].name);
    const auto& geoms = links[l].collisions.empty() ? links[l].visuals : links[l].collisions;
    for (const auto& g : geoms) {
      if (!g.mesh) continue;
      Body b;
      b.name = links[l].name;
      b.key = l;
      b.link = l;
      b.X_LG = g.X_LG;
      b.shape = internal::ReducedHull(*g.mesh, Eigen::Isometry3d::Identity());
      if (b.shape) AddBody(std::move(b), Eigen::Isometry3d::Identity());
    }
  }
}

void CollisionChecker::Impl::AddScene(const scene::Scene& scene) {
  key_names.push_back("floor");
  key_names.push_back("table");
  for (const auto& o : scene.objects) key_names.push_back(o.name);
  disabled.assign(key_names.size() * key_names.size(), 0);
  allowed.assign(key_names.size() * key_names.size(), 0);
  auto add_static = [&](const std::string& name, int key, std::unique_ptr<btConvexHullShape> s,
                        const Eigen::Isometry3d& X_W) {
    Body b;
    b.name = name;
    b.key = key;
    b.shape = std::move(s);
    AddBody(std::move(b), X_W);
  };
  if (params.include_floor) {
    const double f = scene.floor_size_m;
    add_static("floor", keys.floor(),
               internal::BoxHull({f, f, 0.02}, Eigen::Isometry3d::Identity()),
               Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.01)));
  }
  const scene::Table& t = scene.table;
  if (!params.include_table) {
    AddObjectBodies(scene);
    return;
  }
  add_static(
      "table", keys.table(),
      internal::BoxHull({t.size_m.x(), t.size_m.y(), t.thickness_m}, Eigen::Isometry3d::Identity()),
      t.X_WT * Eigen::Translation3d(0, 0, -0.5 * t.thickness_m));
  const double w = params.table_leg_width_m, leg = t.height_m - t.thickness_m;
  const double hx = std::max(0.0, 0.5 * t.size_m.x() - w),
               hy = std::max(0.0, 0.5 * t.size_m.y() - w);
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      if (leg <= 0 || !params.table_legs) break;
      add_static("table", keys.table(),
                 internal::BoxHull({w, w, leg}, Eigen::Isometry3d::Identity()),
                 t.X_WT * Eigen::Translation3d(sx * hx, sy * hy, -t.thickness_m - 0.5 * leg));
    }
  }
  AddObjectBodies(scene);
}

void CollisionChecker::Impl::AddObjectBodies(const scene::Scene& scene) {
  object_bodies.resize(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    if (!o.mesh) continue;
    Body b;
    b.name = o.name;
    b.key = keys.object(static_cast<int>(i));
    b.object = static_cast<int>(i);
    b.shape = internal::ReducedHull(*o.mesh, Eigen::Isometry3d::Identity());
    if (!b.shape) continue;
    object_bodies[i].push_back(static_cast<int>(bodies.size()));
    AddBody(std::move(b), o.X_WO);
  }
}

void CollisionChecker::Impl::DisableAdjacent() {
  std::vector<bool> has_geom(keys.links, false);
  for (const auto& b : bodies) {
    if (b.link >= 0) has_geom[b.link] = true;
  }
  for (int l = 0; l < keys.links; ++l) {
    if (!has_geom[l]) continue;
    const int a = GeometricAncestor(*robot, l, has_geom);
    if (a >= 0) Disable(l, a);
  }
}

void CollisionChecker::Impl::SetMargin(double m) {
  if (m == margin) return;
  margin = m;
  for (auto& b : bodies) {
    if (b.link >= 0) b.shape->setMargin(btScalar(m));
  }
}

void CollisionChecker::Impl::Pose(const std::vector<double>& q) {
  const auto X_WL = scene::ForwardKinematics(*robot, q, X_WB);
  for (auto& b : bodies) {
    if (b.link >= 0) b.co->setWorldTransform(internal::ToBt(X_WL[b.link] * b.X_LG));
  }
}

bool CollisionChecker::Impl::Detect(double self_threshold, double scene_threshold,
                                    CollisionReport* report) {
  // Fresh contacts only: persistent manifolds would carry points from the previous query.
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    dispatcher.getManifoldByIndexInternal(i)->clearManifold();
  }
  world.performDiscreteCollisionDetection();
  bool hit = false;
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
    const int ka = m->getBody0()->getUserIndex(), kb = m->getBody1()->getUserIndex();
    const double threshold = IsRobot(ka) && IsRobot(kb) ? self_threshold : scene_threshold;
    double closest = std::numeric_limits<double>::infinity();
    for (int c = 0; c < m->getNumContacts(); ++c) {
      closest = std::min(closest, static_cast<double>(m->getContactPoint(c).getDistance()));
    }
    if (closest >= threshold) continue;
    hit = true;
    if (!report) return true;
    report->pairs.push_back({key_names[ka], key_names[kb], closest - threshold});
  }
  return hit;
}

void CollisionChecker::Impl::DisableAtHome(const std::vector<std::vector<double>>& homes) {
  const double h = params.home_contact_distance_m;
  SetMargin(h);
  for (const auto& q : homes) {
    Pose(q);
    CollisionReport report;
    Detect(0.0, 0.0, &report);
    for (const auto& p : report.pairs) {
      const int a =
          static_cast<int>(std::find(key_names.begin(), key_names.end(), p.a) - key_names.begin());
      const int b =
          static_cast<int>(std::find(key_names.begin(), key_names.end(), p.b) - key_names.begin());
      // Robot-robot pairs, and the floor under the robot; never the table or an object.
      if ((IsRobot(a) && IsRobot(b)) || a == keys.floor() || b == keys.floor()) Disable(a, b);
    }
  }
}

CollisionChecker::CollisionChecker(const scene::Scene& scene, const scene::RobotModel& robot,
                                   const std::vector<std::vector<double>>& home_configurations,
                                   const CollisionCheckerParams& params)
    : impl_(std::make_unique<Impl>()) {
  if (!(params.home_contact_distance_m >= 0) || !(params.self_padding_m >= 0)) {
    throw std::invalid_argument("CollisionCheckerParams: home_contact_distance_m = " +
                                std::to_string(params.home_contact_distance_m) +
                                " and self_padding_m = " + std::to_string(params.self_padding_m) +
                                " must be >= 0");
  }
  std::vector<std::vector<double>> homes = home_configurations;
  if (homes.empty()) homes.push_back(robot.DefaultPositions());
  for (const auto& q : homes) {
    if (static_cast<int>(q.size()) != robot.num_positions()) {
      throw std::invalid_argument("CollisionChecker: a home configuration has " +
                                  std::to_string(q.size()) + " entries, robot '" + robot.name() +
                                  "' " + std::to_string(robot.num_positions()));
    }
  }
  Impl& m = *impl_;
  m.robot = &robot;
  m.X_WB = scene.robot.X_WB;
  m.params = params;
  m.broadphase.getOverlappingPairCache()->setOverlapFilterCallback(&m);
  m.world.setForceUpdateAllAabbs(false);
  m.homes = homes;
  for (const auto& o : scene.objects) {
    m.object_box_O.push_back(o.mesh ? o.mesh->Bounds().cast<double>() : Eigen::AlignedBox3d());
  }
  m.AddRobot();
  m.AddScene(scene);
  m.DisableAdjacent();
  for (auto& b : m.bodies) m.world.addCollisionObject(b.co.get());
  m.DisableAtHome(homes);
  for (auto& b : m.bodies) m.Reinsert(b);  // forget the pairs formed before the home rules
}

CollisionChecker::~CollisionChecker() {
  for (auto& b : impl_->bodies) impl_->world.removeCollisionObject(b.co.get());
  for (auto& b : impl_->occ_bodies) impl_->occ_world.removeCollisionObject(b.co.get());
}

bool CollisionChecker::InCollision(const std::vector<double>& q, double padding_m,
                                   CollisionReport* report) {
  Impl& m = *impl_;
  if (static_cast<int>(q.size()) != m.robot->num_positions() || !(padding_m >= 0)) {
    throw std::invalid_argument("CollisionChecker::InCollision: q has " + std::to_string(q.size()) +
                                " entries (robot " + std::to_string(m.robot->num_positions()) +
                                "), padding_m = " + std::to_string(padding_m) + " (must be >= 0)");
  }
  ++m.checks;
  m.SetMargin(padding_m);
  m.Pose(q);
  // Robot shapes grow by the padding: robot-scene distances read padding_m short, robot-robot
  // distances twice that.
  const bool hit = m.Detect(m.params.self_padding_m - 2 * padding_m, 0.0, report);
  if (hit && !report) return true;
  return m.OccupancyHit(q, padding_m, report) || hit;
}

bool CollisionChecker::Impl::OccupancyHit(const std::vector<double>& q, double padding_m,
                                          CollisionReport* report) {
  if (field.empty()) return false;
  // Exact: the body's padded shape (posed by Pose) against the voxel boxes.
  struct Touch : btCollisionWorld::ContactResultCallback {
    bool hit = false;
    btScalar addSingleResult(btManifoldPoint& p, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (p.getDistance() < 0) hit = true;
      return 0;
    }
  };
  auto exact = [&](int key) {
    for (Body& b : bodies) {
      if (b.key != key || b.link < 0 || !b.enabled) continue;
      Touch t;
      occ_world.contactTest(b.co.get(), t);
      if (t.hit) return true;
    }
    return false;
  };
  bool hit = false;
  // Conservative first: a link none of whose covering spheres comes near a voxel is clear.
  auto check = [&](const OrientedBox& box, int key) {
    for (const Sphere& sp : CoveringSpheres(box)) {
      if (!field.Hits(sp.center_W, sp.radius_m + padding_m)) continue;
      if (!exact(key)) return;
      hit = true;
      if (report) report->pairs.push_back({key_names[key], "occupancy", -padding_m});
      return;
    }
  };
  const auto boxes = scene::RobotBodyBoxes(*robot, q, X_WB, 0, &link_of);
  std::vector<char> done(key_names.size(), 0);
  for (size_t i = 0; i < boxes.size() && !(hit && !report); ++i) {
    const int l = link_of[i];
    if (done[l] || (!skip_occupancy.empty() && skip_occupancy[l])) continue;
    done[l] = 1;
    check(boxes[i], l);
  }
  // Carried objects (Pose placed their bodies with their links).
  for (size_t o = 0; o < object_bodies.size() && !(hit && !report); ++o) {
    if (object_bodies[o].empty() || bodies[object_bodies[o].front()].link < 0) continue;
    const Body& b = bodies[object_bodies[o].front()];
    OrientedBox box;
    box.X_WB = internal::FromBt(b.co->getWorldTransform()) *
               Eigen::Translation3d(object_box_O[o].center());
    box.half_extents_m = 0.5 * object_box_O[o].sizes();
    for (const Sphere& sp : CoveringSpheres(box)) {
      if (!field.Hits(sp.center_W, sp.radius_m + padding_m)) continue;
      bool touch = false;
      for (const int bi : object_bodies[o]) {
        Touch t;
        occ_world.contactTest(bodies[bi].co.get(), t);
        touch = touch || t.hit;
      }
      if (touch) {
        hit = true;
        if (report)
          report->pairs.push_back(
              {key_names[keys.object(static_cast<int>(o))], "occupancy", -padding_m});
      }
      break;
    }
  }
  return hit;
}

void CollisionChecker::SetObjectPose(int index, const Eigen::Isometry3d& X_WO) {
  Impl& m = *impl_;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(m.object_bodies.size()));
  for (const int b : m.object_bodies[index]) {
    if (m.bodies[b].link >= 0) continue;  // attached: follows its link
    m.bodies[b].co->setWorldTransform(internal::ToBt(X_WO));
    m.world.updateSingleAabb(m.bodies[b].co.get());
  }
}

void CollisionChecker::SetObjectEnabled(int index, bool enabled) {
  Impl& m = *impl_;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(m.object_bodies.size()));
  for (const int b : m.object_bodies[index]) {
    m.bodies[b].enabled = enabled;
    m.Reinsert(m.bodies[b]);
  }
}

void CollisionChecker::AttachObject(int index, const std::string& link,
                                    const Eigen::Isometry3d& X_LO) {
  Impl& m = *impl_;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(m.object_bodies.size()));
  const auto l = m.robot->FindLink(link);
  if (!l) throw std::invalid_argument("AttachObject: robot has no link '" + link + "'");
  for (const int b : m.object_bodies[index]) {
    Impl::Body& body = m.bodies[b];
    body.link = *l;
    body.key = *l;
    body.X_LG = X_LO;
    body.shape->setMargin(btScalar(std::max(0.0, m.margin)));
    m.Reinsert(body);
  }
}

void CollisionChecker::DetachObject(int index) {
  Impl& m = *impl_;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(m.object_bodies.size()));
  for (const int b : m.object_bodies[index]) {
    Impl::Body& body = m.bodies[b];
    body.link = -1;
    body.key = m.keys.object(index);
    body.shape->setMargin(0);
    m.Reinsert(body);
  }
}

void CollisionChecker::SetContactAllowed(int index, const std::string& link, bool allowed) {
  Impl& m = *impl_;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(m.object_bodies.size()));
  const auto l = m.robot->FindLink(link);
  if (!l) throw std::invalid_argument("SetContactAllowed: robot has no link '" + link + "'");
  const size_t n = m.key_names.size(), o = static_cast<size_t>(m.keys.object(index));
  const char value = allowed ? 1 : 0;
  if (m.allowed[o * n + *l] == value) return;
  m.allowed[o * n + *l] = m.allowed[*l * n + o] = value;
  for (const int b : m.object_bodies[index]) m.Reinsert(m.bodies[b]);
}

std::vector<std::pair<std::string, std::string>> CollisionChecker::DisabledPairs() const {
  const Impl& m = *impl_;
  std::vector<std::pair<std::string, std::string>> out;
  for (size_t a = 0; a < m.key_names.size(); ++a) {
    for (size_t b = a + 1; b < m.key_names.size(); ++b) {
      if (m.Disabled(static_cast<int>(a), static_cast<int>(b))) {
        out.emplace_back(m.key_names[a], m.key_names[b]);
      }
    }
  }
  return out;
}

void CollisionChecker::SetOccupancy(const std::vector<Eigen::Vector3d>& centers_W, double voxel_m) {
  Impl& m = *impl_;
  if (!(voxel_m > 0)) {
    throw std::invalid_argument(
        "CollisionChecker::SetOccupancy: voxel_m = " + std::to_string(voxel_m) + " must be > 0");
  }
  std::vector<Eigen::Vector3d> finite;
  finite.reserve(centers_W.size());
  for (const auto& c : centers_W)
    if (c.allFinite()) finite.push_back(c);
  m.occupancy_voxels = static_cast<int>(finite.size());
  m.field = internal::OccupancyField(finite, voxel_m, 0.25);
  for (auto& b : m.occ_bodies) m.occ_world.removeCollisionObject(b.co.get());
  m.occ_bodies.clear();
  // Grid cells sorted by (z, y, x); consecutive cells along x become one box.
  std::vector<Eigen::Vector3i> cells;
  cells.reserve(finite.size());
  for (const auto& c : finite) cells.emplace_back((c / voxel_m).array().floor().cast<int>());
  std::sort(cells.begin(), cells.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::make_tuple(a.z(), a.y(), a.x()) < std::make_tuple(b.z(), b.y(), b.x());
  });
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (size_t i = 0; i < cells.size();) {
    size_t j = i + 1;
    while (j < cells.size() && cells[j].z() == cells[i].z() && cells[j].y() == cells[i].y() &&
           cells[j].x() == cells[j - 1].x() + 1) {
      ++j;
    }
    const double n = static_cast<double>(j - i);
    const Eigen::Vector3d lo = cells[i].cast<double>() * voxel_m;
    Impl::Body b;
    b.name = "occupancy";
    b.shape = internal::BoxHull({n * voxel_m, voxel_m, voxel_m}, Eigen::Isometry3d::Identity());
    b.co = std::make_unique<btCollisionObject>();
    b.co->setCollisionShape(b.shape.get());
    b.co->setWorldTransform(internal::ToBt(Eigen::Isometry3d(
        Eigen::Translation3d(lo + Eigen::Vector3d(0.5 * n, 0.5, 0.5) * voxel_m))));
    m.occ_world.addCollisionObject(b.co.get());
    m.occ_bodies.push_back(std::move(b));
    i = j;
  }
  m.occ_world.updateAabbs();
  // As the home contacts of the scene: a link that touches the occupancy at home (the base
  // over a perceived floor) is not checked against it.
  m.skip_occupancy.assign(m.robot->links().size(), false);
  for (const auto& q : m.homes) {
    std::vector<int> link_of;
    const auto boxes = scene::RobotBodyBoxes(*m.robot, q, m.X_WB, 0, &link_of);
    for (size_t i = 0; i < boxes.size(); ++i) {
      for (const Sphere& sp : CoveringSpheres(boxes[i])) {
        if (m.field.Hits(sp.center_W, sp.radius_m)) m.skip_occupancy[link_of[i]] = true;
      }
    }
  }
}

int CollisionChecker::occupancy_voxels() const { return impl_->occupancy_voxels; }

long CollisionChecker::num_checks() const { return impl_->checks; }

}  // namespace tandem::sim

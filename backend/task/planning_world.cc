#include "task/planning_world.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>

namespace tandem::task {
namespace {

/** The support the objects stand on: the highest one (the table over the floor). */
const perception::PerceivedSupport* TableSupport(const perception::WorldModel& model) {
  const perception::PerceivedSupport* best = nullptr;
  for (const auto& s : model.supports()) {
    if (!best || s.height_m > best->height_m) best = &s;
  }
  return best;
}

/** The rectangle along the hull's principal axes that holds the hull, as a table top. */
scene::Table TableOf(const perception::PerceivedSupport& s, double thickness_m) {
  scene::Table t;
  const Eigen::Vector3d n = s.plane.n_W.normalized();
  const Eigen::Vector3d c = s.centroid_W - s.plane.Height(s.centroid_W) * n;
  Eigen::Vector3d u = n.unitOrthogonal();
  if (!s.hull_W.empty()) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : s.hull_W) {
      const Eigen::Vector3d d = p - c;
      cov += d * d.transpose();
    }
    const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - n * n.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(proj * cov * proj);
    u = eig.eigenvectors().col(2).normalized();
  }
  const Eigen::Vector3d v = n.cross(u);
  double lo_u = 0, hi_u = 0, lo_v = 0, hi_v = 0;
  for (const auto& p : s.hull_W) {
    const Eigen::Vector3d d = p - c;
    lo_u = std::min(lo_u, d.dot(u));
    hi_u = std::max(hi_u, d.dot(u));
    lo_v = std::min(lo_v, d.dot(v));
    hi_v = std::max(hi_v, d.dot(v));
  }
  Eigen::Matrix3d R;
  R << u, v, n;
  t.X_WT = Eigen::Isometry3d::Identity();
  t.X_WT.linear() = R;
  t.X_WT.translation() = c + 0.5 * (lo_u + hi_u) * u + 0.5 * (lo_v + hi_v) * v;
  t.size_m = {hi_u - lo_u, hi_v - lo_v};
  t.height_m = t.X_WT.translation().z();
  t.thickness_m = thickness_m;
  return t;
}

}  // namespace

perception::PerceivedObject PerceivedFit(const grasp::ObjectModel& model,
                                         const Eigen::Isometry3d& X_WO, double fitness,
                                         const std::string& snapshot_id) {
  perception::PerceivedObject o;
  o.model = model.name;
  o.X_WO = X_WO;
  o.fitness = fitness;
  o.snapshot_id = snapshot_id;
  if (model.mesh) {
    const Eigen::AlignedBox3f b = model.mesh->Bounds();
    o.box_min_O = b.min().cast<double>();
    o.box_max_O = b.max().cast<double>();
  }
  return o;
}

int PlanningWorld::FindId(int id) const {
  const auto it = std::find(object_ids.begin(), object_ids.end(), id);
  return it == object_ids.end() ? -1 : static_cast<int>(it - object_ids.begin());
}

PlanningWorld PlanningWorldFrom(const perception::WorldModel& model,
                                const grasp::ObjectDatabase& models,
                                const scene::RobotPlacement& robot,
                                const PlanningWorldParams& params) {
  PlanningWorld w;
  w.scene.name = "perceived";
  w.scene.robot = robot;
  w.voxel_m = model.params().voxel_m;
  if (const auto* s = TableSupport(model)) {
    w.scene.table = TableOf(*s, params.support_thickness_m);
    w.has_support = true;
  } else {
    w.scene.table.size_m = Eigen::Vector2d::Zero();
  }
  for (const auto& o : model.objects()) {
    const grasp::ObjectModel* m = models.Find(o.model);
    if (!m || !m->mesh) continue;
    scene::SceneObject so;
    so.name = "perceived_" + std::to_string(o.id);
    so.mesh_uri = m->mesh_uri;
    so.mesh = m->mesh;
    so.X_WO = o.X_WO;
    so.label = static_cast<uint16_t>(w.scene.objects.size() + 1);
    w.scene.objects.push_back(std::move(so));
    w.object_ids.push_back(o.id);
    w.models.push_back(o.model);
    w.grasps_O.push_back(m->grasps);
  }
  const auto explained = [&](const Eigen::Vector3d& c) {
    return std::any_of(model.objects().begin(), model.objects().end(),
                       [&](const perception::PerceivedObject& o) {
                         return o.Explains(c, params.object_margin_m);
                       });
  };
  const double step = w.voxel_m;
  const int behind = static_cast<int>(params.shadow_depth_m / step);
  for (const auto& c : model.OccupiedVoxels()) {
    if (c.z() < params.floor_clearance_m || explained(c)) continue;
    w.voxels_W.push_back(c);
    if (!model.last_camera_W() || behind <= 0) continue;
    const Eigen::Vector3d ray = (c - *model.last_camera_W()).normalized();
    for (int k = 1; k <= behind; ++k) {
      const Eigen::Vector3d p = c + k * step * ray;
      if (model.At(p) != perception::Occupancy::kUnknown) break;
      if (p.z() >= params.floor_clearance_m && !explained(p)) w.voxels_W.push_back(p);
    }
  }
  return w;
}

}  // namespace tandem::task

#include "sim/internal_bullet_shapes.h"

#include <BulletCollision/CollisionShapes/btShapeHull.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::sim::internal {

btTransform ToBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 basis(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)),
                    btScalar(R(1, 1)), btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)),
                    btScalar(R(2, 2)));
  return btTransform(basis, ToBt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d FromBt(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = X.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = b[r][c];
  }
  out.translation() = FromBt(X.getOrigin());
  return out;
}

namespace {

std::unique_ptr<btConvexHullShape> Reduce(const std::vector<btVector3>& points) {
  if (points.size() < 4) return nullptr;
  btConvexHullShape full(&points[0].x(), static_cast<int>(points.size()), sizeof(btVector3));
  full.setMargin(0);
  btShapeHull reducer(&full);
  if (!reducer.buildHull(0) || reducer.numVertices() < 4) return nullptr;
  auto hull = std::make_unique<btConvexHullShape>(&reducer.getVertexPointer()->x(),
                                                  reducer.numVertices(), sizeof(btVector3));
  hull->setMargin(0);
  hull->optimizeConvexHull();
  return hull;
}

}  // namespace

std::unique_ptr<btConvexHullShape> ReducedHull(const scene::TriMesh& mesh,
                                               const Eigen::Isometry3d& X_FM) {
  std::vector<btVector3> points;
  points.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) points.push_back(ToBt(X_FM * p.cast<double>()));
  return Reduce(points);
}

std::unique_ptr<btConvexHullShape> BoxHull(const Eigen::Vector3d& size_m,
                                           const Eigen::Isometry3d& X_FB) {
  std::vector<btVector3> points;
  for (const double sx : {-0.5, 0.5}) {
    for (const double sy : {-0.5, 0.5}) {
      for (const double sz : {-0.5, 0.5}) {
        points.push_back(
            ToBt(X_FB * Eigen::Vector3d(sx * size_m.x(), sy * size_m.y(), sz * size_m.z())));
      }
    }
  }
  auto hull = std::make_unique<btConvexHullShape>(&points[0].x(), 8, sizeof(btVector3));
  hull->setMargin(0);
  return hull;
}

std::vector<std::unique_ptr<btConvexHullShape>> SlabHulls(const scene::TriMesh& mesh, int slabs) {
  std::vector<std::unique_ptr<btConvexHullShape>> out;
  if (mesh.positions.empty()) return out;
  const Eigen::AlignedBox3f box = mesh.Bounds();
  const int n = std::max(1, slabs);
  const float z0 = box.min().z(), dz = (box.max().z() - box.min().z()) / static_cast<float>(n);
  std::vector<std::vector<btVector3>> points(n);
  auto slab_of = [&](float z) { return std::clamp(static_cast<int>((z - z0) / dz), 0, n - 1); };
  for (const auto& p : mesh.positions) points[slab_of(p.z())].emplace_back(p.x(), p.y(), p.z());
  // Where an edge crosses a cut plane, the crossing point belongs to both slabs.
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      Eigen::Vector3f a = mesh.positions[mesh.indices[t + e]];
      Eigen::Vector3f b = mesh.positions[mesh.indices[t + (e + 1) % 3]];
      if (a.z() > b.z()) std::swap(a, b);
      for (int k = slab_of(a.z()) + 1; k <= slab_of(b.z()); ++k) {
        const float zc = z0 + static_cast<float>(k) * dz;
        const Eigen::Vector3f c = a + (b - a) * ((zc - a.z()) / (b.z() - a.z()));
        points[k - 1].emplace_back(c.x(), c.y(), c.z());
        points[k].emplace_back(c.x(), c.y(), c.z());
      }
    }
  }
  for (auto& slab : points) {
    if (auto hull = Reduce(slab)) out.push_back(std::move(hull));
  }
  return out;
}

namespace {

/** Heights at which the vertical line through (x, y) = c crosses the mesh's triangles. */
std::vector<float> AxisCrossings(const scene::TriMesh& mesh, const Eigen::Vector2f& c) {
  std::vector<float> out;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f a = mesh.positions[mesh.indices[t]];
    const Eigen::Vector3f b = mesh.positions[mesh.indices[t + 1]];
    const Eigen::Vector3f d = mesh.positions[mesh.indices[t + 2]];
    const Eigen::Vector2f e0 = (b - a).head<2>(), e1 = (d - a).head<2>(), q = c - a.head<2>();
    const float det = e0.x() * e1.y() - e0.y() * e1.x();
    if (std::abs(det) < 1e-12f) continue;
    const float u = (q.x() * e1.y() - q.y() * e1.x()) / det;
    const float v = (e0.x() * q.y() - e0.y() * q.x()) / det;
    if (u < 0 || v < 0 || u + v > 1) continue;
    out.push_back(a.z() + u * (b.z() - a.z()) + v * (d.z() - a.z()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

/** Whether the axis at height z is inside the material (an odd number of crossings above). */
bool AxisInside(const std::vector<float>& crossings, float z) {
  const auto above = crossings.end() - std::upper_bound(crossings.begin(), crossings.end(), z);
  return above % 2 == 1;
}

}  // namespace

bool IsOpenVessel(const scene::TriMesh& mesh) {
  if (mesh.positions.empty()) return false;
  const Eigen::AlignedBox3f box = mesh.Bounds();
  const auto crossings = AxisCrossings(mesh, box.center().head<2>());
  const float top = crossings.empty() ? -std::numeric_limits<float>::infinity() : crossings.back();
  return top < box.max().z() - 0.3f * (box.max().z() - box.min().z());
}

std::vector<std::unique_ptr<btConvexHullShape>> SectorSlabHulls(const scene::TriMesh& mesh,
                                                                int slabs, int sectors,
                                                                double sample_step_m) {
  if (sectors <= 1) return SlabHulls(mesh, slabs);
  std::vector<std::unique_ptr<btConvexHullShape>> out;
  if (mesh.positions.empty()) return out;
  const Eigen::AlignedBox3f box = mesh.Bounds();
  const Eigen::Vector2f axis = box.center().head<2>();
  const int n = std::max(1, slabs);
  const float z0 = box.min().z(), dz = (box.max().z() - box.min().z()) / static_cast<float>(n);
  const float sector_rad = static_cast<float>(2 * M_PI) / static_cast<float>(sectors);
  // Points near a cut (within half a sample step) go to both cells, so neighbours overlap
  // instead of leaving slits.
  const float eps = 0.5f * static_cast<float>(sample_step_m);
  std::vector<std::vector<btVector3>> cells(static_cast<size_t>(n) * sectors);
  // A slab whose middle is material on the axis (a stem, a foot, a solid base) stays whole:
  // cut into wedges it would be slivers that fingers slip on. Hollow slabs (walls) get sectors.
  const auto crossings = AxisCrossings(mesh, axis);
  std::vector<bool> solid(n);
  for (int k = 0; k < n; ++k) solid[k] = AxisInside(crossings, z0 + (k + 0.5f) * dz);
  auto add = [&](const Eigen::Vector3f& p) {
    const float zf = (p.z() - z0) / dz;
    const Eigen::Vector2f d = p.head<2>() - axis;
    const float r = d.norm();
    const float af = (std::atan2(d.y(), d.x()) + static_cast<float>(M_PI)) / sector_rad;
    const float zeps = eps / dz, aeps = r > 1e-6f ? eps / (r * sector_rad) : 0.5f;
    for (const float zz : {zf - zeps, zf + zeps}) {
      const int k = std::clamp(static_cast<int>(std::floor(zz)), 0, n - 1);
      for (const float aa : {af - aeps, af + aeps}) {
        const int j =
            solid[k] ? 0 : ((static_cast<int>(std::floor(aa)) % sectors) + sectors) % sectors;
        auto& cell = cells[static_cast<size_t>(k) * sectors + j];
        if (cell.empty() || !(cell.back() == btVector3(p.x(), p.y(), p.z()))) {
          cell.emplace_back(p.x(), p.y(), p.z());
        }
      }
    }
  };
  const float step = static_cast<float>(sample_step_m);
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f a = mesh.positions[mesh.indices[t]];
    const Eigen::Vector3f b = mesh.positions[mesh.indices[t + 1]];
    const Eigen::Vector3f c = mesh.positions[mesh.indices[t + 2]];
    const float longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int m = std::max(1, static_cast<int>(std::ceil(longest / step)));
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; i + j <= m; ++j) {
        const float u = static_cast<float>(i) / m, v = static_cast<float>(j) / m;
        add(a + u * (b - a) + v * (c - a));
      }
    }
  }
  for (auto& cell : cells) {
    if (auto hull = Reduce(cell)) out.push_back(std::move(hull));
  }
  return out;
}

}  // namespace tandem::sim::internal

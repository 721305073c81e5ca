#include "sim/internal_bullet_shapes.h"

#include <BulletCollision/CollisionShapes/btShapeHull.h>

#include <algorithm>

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

}  // namespace tandem::sim::internal

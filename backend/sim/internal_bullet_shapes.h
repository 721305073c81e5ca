#pragma once
/** @file Bullet shapes from Tandem meshes, and conversions (internal: includes Bullet). */

#include <btBulletCollisionCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "scene/mesh.h"

namespace tandem::sim::internal {

btTransform ToBt(const Eigen::Isometry3d& X);
Eigen::Isometry3d FromBt(const btTransform& X);
inline btVector3 ToBt(const Eigen::Vector3d& v) {
  return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())};
}
inline Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

/**
 * The convex hull of `mesh` (its vertices transformed by X_FM into frame F), reduced by
 * btShapeHull to at most ~42 support vertices so that one GJK support query stays cheap.
 * Margin 0 (the caller sets it). Returns nullptr for a mesh with fewer than 4 vertices.
 */
std::unique_ptr<btConvexHullShape> ReducedHull(const scene::TriMesh& mesh,
                                               const Eigen::Isometry3d& X_FM);

/** The hull of an axis-aligned box of `size_m` centered at X_FB (8 vertices, margin 0). */
std::unique_ptr<btConvexHullShape> BoxHull(const Eigen::Vector3d& size_m,
                                           const Eigen::Isometry3d& X_FB);

/**
 * A cheap convex decomposition: the mesh cut into `slabs` horizontal slabs along z of M
 * (triangles clipped at the cut planes), each slab's part reduced to a hull. A stem, a cup's
 * handle side or a glass's foot keep their profile, which one hull of the whole would fill.
 * Slabs with fewer than 4 points are dropped.
 */
std::vector<std::unique_ptr<btConvexHullShape>> SlabHulls(const scene::TriMesh& mesh, int slabs);

/**
 * SlabHulls with each slab also cut into `sectors` angular sectors about the vertical axis
 * through the bounds' center: the wall of a bowl or a cup becomes a ring of thin convex
 * pieces (a 30 degree sector of an 8 cm ring sags 2.7 mm from its chord), so fingers can
 * reach inside a vessel to pinch its rim, which one hull per slab would fill. The surface is
 * sampled (vertices, and triangle points `sample_step_m` apart) so that every cell gets the
 * points that fall in it. Slabs that are solid on the axis (a stem, a foot, a base: an odd
 * number of surface crossings above their middle) stay whole. sectors <= 1 is SlabHulls.
 */
/**
 * Whether the mesh is an open vessel (a cup, bowl or glass): the surface nearest the top on
 * the vertical axis through its bounds' center lies more than 30 % of the height below the
 * top (or there is none), i.e. the axis looks into a cavity.
 */
bool IsOpenVessel(const scene::TriMesh& mesh);

std::vector<std::unique_ptr<btConvexHullShape>> SectorSlabHulls(const scene::TriMesh& mesh,
                                                                int slabs, int sectors,
                                                                double sample_step_m = 0.002);

}  // namespace tandem::sim::internal

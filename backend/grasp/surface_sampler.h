#pragma once
/** @file Uniform-by-area point samples of a mesh surface, with face normals. */

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scene/mesh.h"

namespace tandem::grasp {

/** Points on a mesh surface in the mesh's frame, with the normal of the face each lies on. */
struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;
  /** Unit face normals, oriented by the triangle winding (counter-clockwise = outside). */
  std::vector<Eigen::Vector3f> normals;
  /** Total area of the mesh, m^2. */
  double area_m2 = 0;
};

/**
 * Samples the surface uniformly by area: ceil(area / spacing_m^2) points (so neighbours are
 * about spacing_m apart), each on a triangle drawn with probability proportional to its
 * area at a uniform position inside it. Degenerate triangles are skipped. Deterministic for
 * a given seed (own integer-to-float conversion, no std distributions).
 * Throws std::invalid_argument for spacing_m <= 0, a mesh without area, or more than
 * `max_points` samples.
 */
SurfaceSamples SampleSurface(const scene::TriMesh& mesh, double spacing_m, uint64_t seed,
                             size_t max_points = 5'000'000);

}  // namespace tandem::grasp

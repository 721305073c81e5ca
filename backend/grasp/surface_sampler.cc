#include "grasp/surface_sampler.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace tandem::grasp {
namespace {

/** Uniform double in [0, 1) from 53 random bits: the same on every standard library. */
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

SurfaceSamples SampleSurface(const scene::TriMesh& mesh, double spacing_m, uint64_t seed,
                             size_t max_points) {
  if (!(spacing_m > 0)) {
    throw std::invalid_argument("SampleSurface: spacing_m = " + std::to_string(spacing_m) +
                                ", must be > 0");
  }
  mesh.Validate("SampleSurface");
  const size_t tris = mesh.triangle_count();
  // Cumulative area, and the unit normal of each triangle (zero for degenerate ones).
  std::vector<double> cumulative(tris);
  std::vector<Eigen::Vector3f> face_normal(tris);
  double total = 0;
  for (size_t t = 0; t < tris; ++t) {
    const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
    const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const double area = 0.5 * n.norm();
    face_normal[t] = area > 1e-14 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::Zero();
    total += area > 1e-14 ? area : 0.0;
    cumulative[t] = total;
  }
  if (!(total > 0)) throw std::invalid_argument("SampleSurface: the mesh has no area");
  // The area sums float vertices: a ratio within 1e-6 of an integer is that integer (a 0.1 x
  // 0.2 x 0.3 box at 1 cm is 2200 samples, not 2201).
  const double wanted = std::ceil(total / (spacing_m * spacing_m) * (1 - 1e-6));
  if (wanted > static_cast<double>(max_points)) {
    throw std::invalid_argument("SampleSurface: spacing_m = " + std::to_string(spacing_m) +
                                " gives " + std::to_string(wanted) + " samples, limit " +
                                std::to_string(max_points));
  }
  SurfaceSamples out;
  out.area_m2 = total;
  const size_t n = static_cast<size_t>(wanted);
  out.points.reserve(n);
  out.normals.reserve(n);
  std::mt19937_64 rng(seed);
  for (size_t i = 0; i < n; ++i) {
    const double pick = Uniform01(rng) * total;
    size_t t = static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) -
                                   cumulative.begin());
    t = std::min(t, tris - 1);
    // Uniform in the triangle: sqrt-warped barycentrics.
    const double r1 = std::sqrt(Uniform01(rng)), r2 = Uniform01(rng);
    const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
    const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
    const float wa = static_cast<float>(1 - r1), wb = static_cast<float>(r1 * (1 - r2)),
                wc = static_cast<float>(r1 * r2);
    out.points.push_back(wa * a + wb * b + wc * c);
    out.normals.push_back(face_normal[t]);
  }
  return out;
}

}  // namespace tandem::grasp

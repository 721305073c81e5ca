#pragma once
// Geometric checks shared by the scene tests.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "scene/mesh.h"

namespace tandem::scene::testing {

/** Signed volume by the divergence theorem: positive iff triangles wind outwards. */
inline double SignedVolume(const TriMesh& m) {
  double v = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

/** Fraction of non-degenerate triangles whose vertex normals agree with their winding. */
inline double NormalAgreement(const TriMesh& m) {
  int agree = 0, total = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t i = m.indices[t], j = m.indices[t + 1], k = m.indices[t + 2];
    const Eigen::Vector3f n =
        (m.positions[j] - m.positions[i]).cross(m.positions[k] - m.positions[i]);
    if (n.norm() < 1e-10f) continue;
    ++total;
    agree += n.dot(m.normals[i] + m.normals[j] + m.normals[k]) > 0;
  }
  return total == 0 ? 0.0 : static_cast<double>(agree) / total;
}

/**
 * True when the surface is closed and consistently oriented: after welding vertices by
 * position (1 um), every directed edge of a non-degenerate triangle is matched by exactly
 * one opposite edge.
 */
inline bool IsClosed(const TriMesh& m) {
  using Key = std::tuple<long, long, long>;
  auto key = [&](uint32_t i) {
    const Eigen::Vector3f& p = m.positions[i];
    return Key{std::lround(p.x() * 1e6), std::lround(p.y() * 1e6), std::lround(p.z() * 1e6)};
  };
  std::map<std::pair<Key, Key>, int> directed;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Key k[3] = {key(m.indices[t]), key(m.indices[t + 1]), key(m.indices[t + 2])};
    if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2]) continue;  // degenerate (at an axis)
    for (int e = 0; e < 3; ++e) ++directed[{k[e], k[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    const auto it = directed.find({edge.second, edge.first});
    if (count != 1 || it == directed.end() || it->second != 1) return false;
  }
  return !directed.empty();
}

}  // namespace tandem::scene::testing

#include "scene/mesh.h"

#include <cmath>
#include <stdexcept>

namespace tandem::scene {

Eigen::AlignedBox3f TriMesh::Bounds() const {
  Eigen::AlignedBox3f box;
  if (positions.empty()) {
    box.min().setZero();
    box.max().setZero();
    return box;
  }
  for (const auto& p : positions) box.extend(p);
  return box;
}

void TriMesh::ComputeNormals() {
  normals.assign(positions.size(), Eigen::Vector3f::Zero());
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    // Cross product length is twice the area, so this is area-weighted.
    const Eigen::Vector3f n = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
    normals[a] += n;
    normals[b] += n;
    normals[c] += n;
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 1e-12f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

void TriMesh::Transform(const Eigen::Isometry3f& X, const Eigen::Vector3f& scale) {
  for (auto& p : positions) p = X * Eigen::Vector3f(p.cwiseProduct(scale));
  // Normals transform with the inverse transpose of the scale.
  const Eigen::Vector3f inv_scale = scale.cwiseInverse();
  for (auto& n : normals) n = (X.linear() * n.cwiseProduct(inv_scale)).normalized();
  // A mirroring scale flips the winding.
  if (scale.x() * scale.y() * scale.z() < 0) {
    for (size_t t = 0; t + 2 < indices.size(); t += 3) std::swap(indices[t + 1], indices[t + 2]);
  }
}

void TriMesh::Append(const TriMesh& other) {
  const uint32_t base = static_cast<uint32_t>(positions.size());
  const bool keep_uvs =
      (uvs.size() == positions.size()) && (other.uvs.size() == other.positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  if (keep_uvs) {
    uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  } else {
    uvs.clear();
  }
  for (uint32_t i : other.indices) indices.push_back(base + i);
}

void TriMesh::Validate(const std::string& what) const {
  if (indices.size() % 3 != 0) {
    throw std::invalid_argument(what + ": index count " + std::to_string(indices.size()) +
                                " is not a multiple of 3");
  }
  if (normals.size() != positions.size()) {
    throw std::invalid_argument(what + ": " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(positions.size()) + " vertices");
  }
  if (!uvs.empty() && uvs.size() != positions.size()) {
    throw std::invalid_argument(what + ": " + std::to_string(uvs.size()) + " uvs for " +
                                std::to_string(positions.size()) + " vertices");
  }
  for (uint32_t i : indices) {
    if (i >= positions.size()) {
      throw std::invalid_argument(what + ": index " + std::to_string(i) + " >= vertex count " +
                                  std::to_string(positions.size()));
    }
  }
}

TriMesh MakeBox(const Eigen::Vector3f& size_m) {
  TriMesh m;
  const Eigen::Vector3f h = 0.5f * size_m;
  // Six faces with their own vertices so that normals are flat.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        p[u] = su[k] * h[u];
        p[v] = sv[k] * h[v];
        m.positions.push_back(p);
        m.normals.push_back(n);
        m.uvs.emplace_back(0.5f * (su[k] + 1), 0.5f * (1 - sv[k]));
      }
      // (u, v, axis) is right-handed, so counter-clockwise seen from +axis is (0,1,2).
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
  return m;
}

TriMesh MakeCylinder(float radius_m, float length_m, int segments) {
  const float h = 0.5f * length_m;
  return MakeLathe({{0, -h}, {radius_m, -h}, {radius_m, h}, {0, h}}, segments);
}

TriMesh MakeSphere(float radius_m, int segments, int rings) {
  std::vector<Eigen::Vector2f> profile;
  for (int i = 0; i <= rings; ++i) {
    const float a = static_cast<float>(-M_PI / 2 + M_PI * i / rings);
    profile.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a));
  }
  profile.front().x() = 0;
  profile.back().x() = 0;
  TriMesh m = MakeLathe(profile, segments);
  // Smooth normals for a sphere are the radial direction.
  for (size_t i = 0; i < m.positions.size(); ++i) m.normals[i] = m.positions[i].normalized();
  return m;
}

TriMesh MakeLathe(const std::vector<Eigen::Vector2f>& profile_rz, int segments) {
  if (profile_rz.size() < 2) throw std::invalid_argument("MakeLathe: profile needs >= 2 points");
  if (segments < 3) throw std::invalid_argument("MakeLathe: segments must be >= 3");
  TriMesh m;
  // Each profile edge becomes its own ring band with duplicated vertices, so that creases
  // (the bottom rim of a cup) stay sharp; normals are computed per band.
  for (size_t e = 0; e + 1 < profile_rz.size(); ++e) {
    const Eigen::Vector2f& a = profile_rz[e];
    const Eigen::Vector2f& b = profile_rz[e + 1];
    const Eigen::Vector2f d = b - a;
    if (d.norm() < 1e-9f) continue;
    // Outward normal of the edge in the (r, z) plane for a profile going bottom-up.
    const Eigen::Vector2f n2 = Eigen::Vector2f(d.y(), -d.x()).normalized();
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int s = 0; s <= segments; ++s) {
      const float phi = static_cast<float>(2 * M_PI * s / segments);
      const float c = std::cos(phi), sn = std::sin(phi);
      for (const Eigen::Vector2f& p : {a, b}) {
        m.positions.emplace_back(p.x() * c, p.x() * sn, p.y());
        m.normals.emplace_back(n2.x() * c, n2.x() * sn, n2.y());
        m.uvs.emplace_back(static_cast<float>(s) / segments, p == a ? 1.0f : 0.0f);
      }
    }
    for (int s = 0; s < segments; ++s) {
      const uint32_t i0 = base + 2 * s, i1 = i0 + 1, i2 = i0 + 2, i3 = i0 + 3;
      // Counter-clockwise seen from the outward normal side.
      m.indices.insert(m.indices.end(), {i0, i2, i3, i0, i3, i1});
    }
  }
  return m;
}

}  // namespace tandem::scene

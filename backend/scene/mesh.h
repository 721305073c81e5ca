#pragma once
/** @file Triangle meshes, the geometry every module shares. */

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "common/image.h"

namespace tandem::scene {

/**
 * An indexed triangle mesh in its own frame M, in meters.
 * positions, normals and (optional) uvs are per vertex; indices hold 3 per triangle.
 * A texture, when present, is sampled with the uvs (v = 0 at the image's top row).
 */
struct TriMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uvs;  // empty or one per vertex
  std::vector<uint32_t> indices;
  /** Optional diffuse texture. shared_ptr: several meshes of one file share one image. */
  std::shared_ptr<const ImageRgb8> texture;

  size_t triangle_count() const { return indices.size() / 3; }
  size_t vertex_count() const { return positions.size(); }
  /** Axis-aligned bounds in M; both zero for an empty mesh. */
  Eigen::AlignedBox3f Bounds() const;
  /** Recomputes per-vertex normals as area-weighted face normals. */
  void ComputeNormals();
  /** Applies X (and its rotation to normals) and a uniform or per-axis scale first. */
  void Transform(const Eigen::Isometry3f& X,
                 const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());
  /** Appends other (geometry only; the texture of `this` is kept). */
  void Append(const TriMesh& other);
  /** Throws std::invalid_argument if indices are out of range or arrays disagree in size. */
  void Validate(const std::string& what) const;
};

/** Immutable, shared mesh: loaded once, referenced by robot links and scene objects. */
using MeshPtr = std::shared_ptr<const TriMesh>;

/** Primitive meshes, centered at the origin of M (z up for cylinders). */
TriMesh MakeBox(const Eigen::Vector3f& size_m);
TriMesh MakeCylinder(float radius_m, float length_m, int segments = 24);
TriMesh MakeSphere(float radius_m, int segments = 16, int rings = 10);

/**
 * Surface of revolution about z of a profile of (radius, z) points, ordered from the bottom
 * center outwards and up (a lathe, as a potter turns a cup). Closed at either end where the
 * profile's radius is 0 there. Throws std::invalid_argument for fewer than 2 points.
 */
TriMesh MakeLathe(const std::vector<Eigen::Vector2f>& profile_rz, int segments = 32);

}  // namespace tandem::scene

#pragma once
/** @file GPU copies of TriMeshes (vertex arrays, buffers, textures), cached by pointer (internal).
 */

#include <cstddef>
#include <unordered_map>

#include "render/internal_gl_check.h"
#include "scene/mesh.h"

namespace tandem::render::internal {

/** The GL objects of one uploaded mesh. */
struct GlMesh {
  GLuint vao = 0;
  GLuint vertex_buffer = 0;  // interleaved p_MV (3), n_M (3), uv (2) floats
  GLuint index_buffer = 0;
  GLsizei index_count = 0;
  GLuint texture = 0;  // 0 when the mesh has no texture or no uvs
  /** Bounding sphere in the mesh frame M (for draw ordering), m. */
  Eigen::Vector3f center_M = Eigen::Vector3f::Zero();
  float radius_m = 0;
};

/**
 * Uploads each distinct TriMesh once and keeps it on the GPU while anyone holds the mesh.
 * Entries hold the MeshPtr, so a pointer is never reused for another mesh while cached.
 * Needs a current GL context for its whole life (construct and destroy on the GL thread).
 */
class GlMeshCache {
 public:
  GlMeshCache() = default;
  ~GlMeshCache();
  GlMeshCache(const GlMeshCache&) = delete;
  GlMeshCache& operator=(const GlMeshCache&) = delete;

  /**
   * The GPU copy of `mesh`, uploading it on first use. Throws std::invalid_argument if the
   * mesh is inconsistent (TriMesh::Validate), std::runtime_error on a GL error.
   */
  const GlMesh& Get(const scene::MeshPtr& mesh);
  /** Frees the meshes that only this cache still references. */
  void Trim();
  size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    scene::MeshPtr mesh;
    GlMesh gl;
  };
  std::unordered_map<const scene::TriMesh*, Entry> entries_;
};

}  // namespace tandem::render::internal

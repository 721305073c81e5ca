#include "render/internal_gl_mesh_cache.h"

#include <stdexcept>
#include <vector>

namespace tandem::render::internal {
namespace {

constexpr int kFloatsPerVertex = 8;

std::vector<float> InterleaveVertices(const scene::TriMesh& mesh) {
  const bool has_uvs = mesh.uvs.size() == mesh.positions.size();
  std::vector<float> data(mesh.positions.size() * kFloatsPerVertex, 0.0f);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    float* v = &data[i * kFloatsPerVertex];
    for (int k = 0; k < 3; ++k) {
      v[k] = mesh.positions[i][k];
      v[3 + k] = mesh.normals[i][k];
    }
    if (has_uvs) {
      v[6] = mesh.uvs[i].x();
      v[7] = mesh.uvs[i].y();
    }
  }
  return data;
}

/** Uploads an 8-bit gray, RGB or RGBA image with mipmaps; row 0 lands at t = 0 (v = 0). */
GLuint UploadTexture(const ImageRgb8& image) {
  GLenum format = GL_RGB;
  GLenum internal_format = GL_RGB8;
  if (image.channels() == 1) {
    format = GL_RED;
    internal_format = GL_R8;
  } else if (image.channels() == 4) {
    format = GL_RGBA;
    internal_format = GL_RGBA8;
  } else if (image.channels() != 3) {
    throw std::invalid_argument("mesh texture has " + std::to_string(image.channels()) +
                                " channels; 1, 3 or 4 are supported");
  }
  GLuint texture = 0;
  TANDEM_GL(glGenTextures(1, &texture));
  TANDEM_GL(glBindTexture(GL_TEXTURE_2D, texture));
  TANDEM_GL(glPixelStorei(GL_UNPACK_ALIGNMENT, 1));
  TANDEM_GL(glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), image.width(),
                         image.height(), 0, format, GL_UNSIGNED_BYTE, image.data()));
  if (image.channels() == 1) {
    const GLint gray[] = {GL_RED, GL_RED, GL_RED, GL_ONE};
    TANDEM_GL(glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, gray));
  }
  TANDEM_GL(glGenerateMipmap(GL_TEXTURE_2D));
  TANDEM_GL(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR));
  TANDEM_GL(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR));
  TANDEM_GL(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT));
  TANDEM_GL(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT));
  return texture;
}

void SetVertexLayout() {
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  const auto offset = [](int floats) {
    // GL takes offsets into the bound buffer as pointers.
    return reinterpret_cast<const void*>(  // NOLINT(performance-no-int-to-ptr)
        static_cast<uintptr_t>(floats * sizeof(float)));
  };
  for (GLuint attribute = 0; attribute < 3; ++attribute) {
    TANDEM_GL(glEnableVertexAttribArray(attribute));
  }
  TANDEM_GL(glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, offset(0)));
  TANDEM_GL(glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, offset(3)));
  TANDEM_GL(glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, offset(6)));
}

/** Fills `gl` as it goes, so that the caller can release a half-made upload. */
void Upload(const scene::TriMesh& mesh, GlMesh& gl) {
  mesh.Validate("rendered mesh");
  const std::vector<float> vertices = InterleaveVertices(mesh);
  TANDEM_GL(glGenVertexArrays(1, &gl.vao));
  TANDEM_GL(glBindVertexArray(gl.vao));
  TANDEM_GL(glGenBuffers(1, &gl.vertex_buffer));
  TANDEM_GL(glBindBuffer(GL_ARRAY_BUFFER, gl.vertex_buffer));
  TANDEM_GL(glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                         vertices.data(), GL_STATIC_DRAW));
  SetVertexLayout();
  TANDEM_GL(glGenBuffers(1, &gl.index_buffer));
  TANDEM_GL(glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gl.index_buffer));
  TANDEM_GL(glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                         static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(uint32_t)),
                         mesh.indices.data(), GL_STATIC_DRAW));
  TANDEM_GL(glBindVertexArray(0));
  gl.index_count = static_cast<GLsizei>(mesh.indices.size());
  const Eigen::AlignedBox3f bounds = mesh.Bounds();
  gl.center_M = bounds.center();
  gl.radius_m = 0.5f * bounds.diagonal().norm();
  if (mesh.texture && !mesh.texture->empty() && mesh.uvs.size() == mesh.positions.size()) {
    gl.texture = UploadTexture(*mesh.texture);
  }
}

void Release(GlMesh& gl) {
  glDeleteTextures(1, &gl.texture);
  glDeleteBuffers(1, &gl.index_buffer);
  glDeleteBuffers(1, &gl.vertex_buffer);
  glDeleteVertexArrays(1, &gl.vao);
  gl = GlMesh{};
}

}  // namespace

GlMeshCache::~GlMeshCache() {
  for (auto& [key, entry] : entries_) {
    Release(entry.gl);
  }
}

const GlMesh& GlMeshCache::Get(const scene::MeshPtr& mesh) {
  auto it = entries_.find(mesh.get());
  if (it != entries_.end()) {
    return it->second.gl;
  }
  Entry entry{mesh, {}};
  try {
    Upload(*mesh, entry.gl);
  } catch (...) {
    Release(entry.gl);
    throw;
  }
  return entries_.emplace(mesh.get(), std::move(entry)).first->second.gl;
}

void GlMeshCache::Trim() {
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (it->second.mesh.use_count() == 1) {
      Release(it->second.gl);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace tandem::render::internal

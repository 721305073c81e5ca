#pragma once
/** @file A linked GLSL program built from embedded shader files (internal). */

#include <string>

#include "render/internal_gl_check.h"

namespace tandem::render::internal {

/**
 * A vertex + fragment program. Needs a current GL context for its whole life.
 * Throws std::runtime_error with the shader's file name and the compile or link log.
 */
class GlProgram {
 public:
  /** Compiles shaders/<vertex_file> and shaders/<fragment_file> (embedded) and links them. */
  GlProgram(const std::string& vertex_file, const std::string& fragment_file);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  GLuint id() const { return id_; }
  const std::string& name() const { return name_; }
  /**
   * Location of a uniform; throws std::runtime_error naming it if the program has none
   * (catches typos; uniforms the compiler optimised away must not be asked for).
   */
  GLint Uniform(const char* uniform_name) const;

 private:
  std::string name_;  // "phong.vert + phong.frag"
  GLuint id_ = 0;
};

}  // namespace tandem::render::internal

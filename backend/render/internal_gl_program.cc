#include "render/internal_gl_program.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "render/internal_shaders.h"

namespace tandem::render::internal {
namespace {

std::string ShaderLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(std::max(length, 1)), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return std::string(log.data());
}

std::string ProgramLog(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(std::max(length, 1)), '\0');
  glGetProgramInfoLog(program, length, nullptr, log.data());
  return std::string(log.data());
}

/** Compiles one embedded shader file; the caller owns the returned shader. */
GLuint CompileShader(GLenum stage, const std::string& file) {
  const std::optional<std::string_view> source = shaders::EmbeddedFile(file);
  if (!source) {
    throw std::runtime_error("shader '" + file + "' is not embedded in the binary");
  }
  const GLuint shader = glCreateShader(stage);
  if (shader == 0) {
    CheckGlError(("glCreateShader for " + file).c_str());
  }
  const GLchar* text = source->data();
  const GLint length = static_cast<GLint>(source->size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = ShaderLog(shader);
    glDeleteShader(shader);
    throw std::runtime_error("compiling shader '" + file + "' failed:\n" + log);
  }
  CheckGlError(("compiling shader " + file).c_str());
  return shader;
}

}  // namespace

GlProgram::GlProgram(const std::string& vertex_file, const std::string& fragment_file)
    : name_(vertex_file + " + " + fragment_file) {
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex_file);
  GLuint fs = 0;
  try {
    fs = CompileShader(GL_FRAGMENT_SHADER, fragment_file);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  // Shaders are flagged for deletion and go away with the program.
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = ProgramLog(id_);
    glDeleteProgram(id_);
    throw std::runtime_error("linking program '" + name_ + "' failed:\n" + log);
  }
  CheckGlError(("linking program " + name_).c_str());
}

GlProgram::~GlProgram() { glDeleteProgram(id_); }

GLint GlProgram::Uniform(const char* uniform_name) const {
  const GLint location = glGetUniformLocation(id_, uniform_name);
  if (location < 0) {
    throw std::runtime_error("program '" + name_ + "' has no active uniform '" + uniform_name +
                             "'");
  }
  return location;
}

}  // namespace tandem::render::internal

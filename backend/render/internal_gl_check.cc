#include "render/internal_gl_check.h"

#include <cstdio>
#include <stdexcept>

namespace tandem::render::internal {

std::string GlErrorString(GLenum code) {
  const char* name = "unknown GL error";
  switch (code) {
    case GL_INVALID_ENUM:
      name = "GL_INVALID_ENUM";
      break;
    case GL_INVALID_VALUE:
      name = "GL_INVALID_VALUE";
      break;
    case GL_INVALID_OPERATION:
      name = "GL_INVALID_OPERATION";
      break;
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      name = "GL_INVALID_FRAMEBUFFER_OPERATION";
      break;
    case GL_OUT_OF_MEMORY:
      name = "GL_OUT_OF_MEMORY";
      break;
    default:
      break;
  }
  char hex[16];
  std::snprintf(hex, sizeof(hex), "0x%04X", static_cast<unsigned>(code));
  return std::string(name) + " (" + hex + ")";
}

void CheckGlError(const char* call) {
  GLenum code = glGetError();
  if (code == GL_NO_ERROR) {
    return;
  }
  std::string message = std::string(call) + " failed: " + GlErrorString(code);
  // Errors queue up; report them all (bounded, as a lost context can repeat forever).
  for (int i = 0; i < 8 && (code = glGetError()) != GL_NO_ERROR; ++i) {
    message += ", then " + GlErrorString(code);
  }
  throw std::runtime_error(message);
}

}  // namespace tandem::render::internal

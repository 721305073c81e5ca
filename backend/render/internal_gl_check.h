#pragma once
/**
 * @file OpenGL 3.3 core declarations and error checks for the render module (internal).
 * Core entry points come from glvnd's libOpenGL, which exports them, so no loader is needed.
 */

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#include <string>

namespace tandem::render::internal {

/** "GL_INVALID_OPERATION (0x0502)" for a glGetError() code. */
std::string GlErrorString(GLenum code);

/**
 * Throws std::runtime_error "<call> failed: GL_... (0x...)" if glGetError() reports an
 * error (all pending errors are drained and named).
 */
void CheckGlError(const char* call);

}  // namespace tandem::render::internal

/** Runs one GL call and throws, naming the call as written, if it raised a GL error. */
#define TANDEM_GL(call)                              \
  do {                                               \
    call;                                            \
    ::tandem::render::internal::CheckGlError(#call); \
  } while (false)

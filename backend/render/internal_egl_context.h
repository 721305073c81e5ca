#pragma once
/** @file A headless EGL context for desktop OpenGL 3.3 core (internal to the render module). */

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <memory>
#include <string>

namespace tandem::render::internal {

/** "EGL_BAD_ALLOC (0x3003)" for an eglGetError() code. */
std::string EglErrorString(EGLint code);

/**
 * Throws std::runtime_error "<call> failed: EGL_... (0x....)" with eglGetError()'s code and,
 * when given, what was being attempted (e.g. the display's name).
 */
[[noreturn]] void ThrowEglError(const std::string& call, const std::string& context = {});

/**
 * An OpenGL 3.3 core context with no surface, on an EGL display obtained without a window
 * system: the device platform (EGL_EXT_platform_device, a GPU or Mesa's software device) or
 * Mesa's surfaceless platform. Rendering goes to framebuffer objects.
 *
 * Threading: Create() makes the context current on the calling thread, and it stays bound
 * there; the destructor must run on the same thread.
 */
class EglContext {
 public:
  /**
   * `platform` is "auto" (a hardware EGL device if one works, else surfaceless, else Mesa's
   * software device), "device" (hardware devices first, then software ones) or
   * "surfaceless". Throws std::invalid_argument for another value, std::runtime_error naming
   * each display tried and the EGL call that failed there when none gives a context.
   */
  static std::unique_ptr<EglContext> Create(const std::string& platform);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /** E.g. "EGL 1.5 surfaceless" or "EGL 1.5 device /dev/dri/renderD128". */
  const std::string& description() const { return description_; }

 private:
  EglContext(EGLDisplay display, EGLContext context, std::string description)
      : display_(display), context_(context), description_(std::move(description)) {}

  EGLDisplay display_;
  EGLContext context_;
  std::string description_;
};

}  // namespace tandem::render::internal

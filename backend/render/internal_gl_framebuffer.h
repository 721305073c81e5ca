#pragma once
/** @file The off-screen framebuffer with color, depth-in-meters and label targets (internal). */

#include "render/internal_gl_check.h"

namespace tandem::render::internal {

/** Color attachment indices, matching the fragment shaders' output locations. */
enum Attachment : int { kColorAttachment = 0, kDepthAttachment = 1, kLabelAttachment = 2 };

/**
 * One framebuffer with three color targets written in a single pass (MRT): RGBA8 color,
 * R32F depth in meters and R16UI labels, plus a depth renderbuffer for the z-test.
 * With MSAA the targets are multisampled and Resolve() blits them into a second,
 * single-sample framebuffer that readback uses. Needs a current GL context for its life.
 */
class GlFramebuffer {
 public:
  GlFramebuffer() = default;
  ~GlFramebuffer();
  GlFramebuffer(const GlFramebuffer&) = delete;
  GlFramebuffer& operator=(const GlFramebuffer&) = delete;

  /**
   * Allocates the targets when size or sample count changed (otherwise does nothing).
   * Throws std::invalid_argument if `samples` exceeds what the driver offers for integer
   * targets, std::runtime_error if the framebuffer is incomplete.
   */
  void Resize(int width, int height, int samples);
  /** The framebuffer to draw into. */
  GLuint draw_framebuffer() const { return draw_.fbo; }
  /** The single-sample framebuffer to read from (the draw one without MSAA). */
  GLuint read_framebuffer() const { return samples_ > 0 ? resolve_.fbo : draw_.fbo; }
  /** With MSAA, resolves the wanted targets into the read framebuffer. */
  void Resolve(bool color, bool depth, bool labels);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Target {
    GLuint fbo = 0;
    GLuint color[3] = {0, 0, 0};  // indexed by Attachment
    GLuint z_buffer = 0;
  };
  void Release();

  Target draw_;
  Target resolve_;
  int width_ = 0;
  int height_ = 0;
  int samples_ = 0;
};

}  // namespace tandem::render::internal

#include "render/internal_gl_framebuffer.h"

#include <stdexcept>
#include <string>

namespace tandem::render::internal {
namespace {

constexpr GLenum kColorFormats[3] = {GL_RGBA8, GL_R32F, GL_R16UI};

std::string FramebufferStatusString(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_UNDEFINED:
      return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    default:
      return "framebuffer status " + std::to_string(status);
  }
}

GLuint MakeRenderbuffer(GLenum format, int width, int height, int samples) {
  GLuint rb = 0;
  TANDEM_GL(glGenRenderbuffers(1, &rb));
  TANDEM_GL(glBindRenderbuffer(GL_RENDERBUFFER, rb));
  if (samples > 0) {
    TANDEM_GL(glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height));
  } else {
    TANDEM_GL(glRenderbufferStorage(GL_RENDERBUFFER, format, width, height));
  }
  return rb;
}

/** Creates a framebuffer with the three color targets and, if asked, a z-buffer. */
void MakeTarget(int width, int height, int samples, bool with_z, GLuint& fbo, GLuint* color,
                GLuint& z_buffer) {
  TANDEM_GL(glGenFramebuffers(1, &fbo));
  TANDEM_GL(glBindFramebuffer(GL_FRAMEBUFFER, fbo));
  for (int i = 0; i < 3; ++i) {
    color[i] = MakeRenderbuffer(kColorFormats[i], width, height, samples);
    TANDEM_GL(glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_RENDERBUFFER,
                                        color[i]));
  }
  if (with_z) {
    z_buffer = MakeRenderbuffer(GL_DEPTH_COMPONENT24, width, height, samples);
    TANDEM_GL(
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, z_buffer));
  }
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("glCheckFramebufferStatus: " + FramebufferStatusString(status) +
                             " for " + std::to_string(width) + "x" + std::to_string(height) +
                             " with " + std::to_string(samples) + " samples");
  }
}

void CheckSamples(int samples) {
  if (samples < 0) {
    throw std::invalid_argument("RendererParams.msaa_samples = " + std::to_string(samples) +
                                " must be >= 0");
  }
  if (samples == 0) {
    return;
  }
  GLint max_integer = 0;
  TANDEM_GL(glGetIntegerv(GL_MAX_INTEGER_SAMPLES, &max_integer));
  if (samples > max_integer) {
    throw std::invalid_argument("RendererParams.msaa_samples = " + std::to_string(samples) +
                                " exceeds GL_MAX_INTEGER_SAMPLES = " + std::to_string(max_integer) +
                                " of this driver");
  }
}

}  // namespace

GlFramebuffer::~GlFramebuffer() { Release(); }

void GlFramebuffer::Release() {
  for (Target* t : {&draw_, &resolve_}) {
    glDeleteFramebuffers(1, &t->fbo);
    glDeleteRenderbuffers(3, t->color);
    glDeleteRenderbuffers(1, &t->z_buffer);
    *t = Target{};
  }
  width_ = height_ = samples_ = 0;
}

void GlFramebuffer::Resize(int width, int height, int samples) {
  if (width == width_ && height == height_ && samples == samples_ && draw_.fbo != 0) {
    return;
  }
  CheckSamples(samples);
  Release();
  MakeTarget(width, height, samples, true, draw_.fbo, draw_.color, draw_.z_buffer);
  if (samples > 0) {
    MakeTarget(width, height, 0, false, resolve_.fbo, resolve_.color, resolve_.z_buffer);
  }
  width_ = width;
  height_ = height;
  samples_ = samples;
}

void GlFramebuffer::Resolve(bool color, bool depth, bool labels) {
  if (samples_ == 0) {
    return;
  }
  TANDEM_GL(glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_.fbo));
  TANDEM_GL(glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_.fbo));
  const bool wanted[3] = {color, depth, labels};
  for (int i = 0; i < 3; ++i) {
    if (!wanted[i]) {
      continue;
    }
    // Color averages its samples; depth in meters does too (edge pixels get a mix, as a
    // real sensor's flying pixels); integer labels take one sample, as GL specifies.
    const GLenum buffer = GL_COLOR_ATTACHMENT0 + i;
    TANDEM_GL(glReadBuffer(buffer));
    TANDEM_GL(glDrawBuffers(1, &buffer));
    TANDEM_GL(glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                                GL_NEAREST));
  }
  TANDEM_GL(glBindFramebuffer(GL_FRAMEBUFFER, 0));
}

}  // namespace tandem::render::internal

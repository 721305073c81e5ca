#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "common/stopwatch.h"
#include "render/internal_egl_context.h"
#include "render/internal_gl_check.h"
#include "render/internal_gl_framebuffer.h"
#include "render/internal_gl_mesh_cache.h"
#include "render/internal_gl_program.h"

namespace tandem::render {
namespace {

using Clock = std::chrono::steady_clock;
using internal::GlMesh;
using internal::GlProgram;

/** params.platform, or TANDEM_EGL_PLATFORM when set; the message names where it came from. */
std::string ResolvePlatform(const RendererParams& params) {
  const char* env = std::getenv("TANDEM_EGL_PLATFORM");
  const bool from_env = env != nullptr && *env != '\0';
  std::string platform = from_env ? std::string(env) : params.platform;
  if (platform != "auto" && platform != "device" && platform != "surfaceless") {
    throw std::invalid_argument(
        std::string(from_env ? "TANDEM_EGL_PLATFORM" : "RendererParams.platform") + " = '" +
        platform + "' is not one of auto, device, surfaceless");
  }
  return platform;
}

void ValidateRequest(const RenderRequest& request) {
  const CameraView& view = request.camera;
  view.intrinsics.Validate();
  if (!(view.near_m > 0)) {
    throw std::invalid_argument("camera.near_m = " + std::to_string(view.near_m) + " must be > 0");
  }
  if (!(view.far_m > view.near_m)) {
    throw std::invalid_argument("camera.far_m = " + std::to_string(view.far_m) +
                                " must be > near_m = " + std::to_string(view.near_m));
  }
  if (!(request.ambient >= 0 && request.ambient <= 1)) {
    throw std::invalid_argument("ambient = " + std::to_string(request.ambient) +
                                " is outside 0..1");
  }
  if (!(request.light_dir_W.norm() > 1e-6f)) {
    throw std::invalid_argument("light_dir_W must be a nonzero direction");
  }
}

/**
 * Camera optical frame C -> GL clip space for pinhole intrinsics. With w_clip = z_C, window
 * x = u + 0.5 for u = fx x/z + cx (pixel centers at integer u, GL's at half-integers), and
 * window y = v + 0.5: the image is drawn upside down in GL terms, so glReadPixels' first
 * row is the image's top row and no CPU flip is needed. z maps [near, far] to [-1, 1].
 */
Eigen::Matrix4f ClipFromCamera(const CameraView& view) {
  const CameraIntrinsics& k = view.intrinsics;
  const double w = k.width, h = k.height, n = view.near_m, f = view.far_m;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2 * k.fx_px / w;
  m(0, 2) = (2 * k.cx_px + 1) / w - 1;
  m(1, 1) = 2 * k.fy_px / h;
  m(1, 2) = (2 * k.cy_px + 1) / h - 1;
  m(2, 2) = (f + n) / (f - n);
  m(2, 3) = -2 * f * n / (f - n);
  m(3, 2) = 1;
  return m.cast<float>();
}

/** Uniform locations of one program; -1 for those it does not have. */
struct Uniforms {
  GLint X_CM = -1, clip_from_C = -1, label = -1;
  GLint rgba = -1, use_texture = -1, texture_rgb = -1, light_dir_C = -1, ambient = -1;
};

Uniforms FindUniforms(const GlProgram& program, bool shaded) {
  Uniforms u;
  u.X_CM = program.Uniform("X_CM");
  u.clip_from_C = program.Uniform("clip_from_C");
  u.label = program.Uniform("label");
  if (shaded) {
    u.rgba = program.Uniform("rgba");
    u.use_texture = program.Uniform("use_texture");
    u.texture_rgb = program.Uniform("texture_rgb");
    u.light_dir_C = program.Uniform("light_dir_C");
    u.ambient = program.Uniform("ambient");
  }
  return u;
}

std::string GlString(GLenum name) {
  const GLubyte* s = glGetString(name);
  internal::CheckGlError("glGetString");
  return s != nullptr ? reinterpret_cast<const char*>(s) : "?";
}

class RendererImpl final : public Renderer {
 public:
  explicit RendererImpl(const RendererParams& params);
  void Render(const std::vector<DrawItem>& items, const RenderRequest& request,
              RenderOutput& out) override;
  const RenderTiming& last_timing() const override { return timing_; }
  std::string device_description() const override { return description_; }
  void TrimMeshCache() override { meshes_.Trim(); }
  size_t cached_mesh_count() const override { return meshes_.size(); }

 private:
  void WarmUp();
  void BeginFrame(const RenderRequest& request);
  void SetFrameUniforms(const RenderRequest& request, const Uniforms& u);
  void SortItems(const std::vector<DrawItem>& items, const Eigen::Isometry3d& X_CW);
  void DrawOne(const DrawItem& item, const Eigen::Isometry3d& X_CW, const Uniforms& u);
  void DrawTranslucent(const Eigen::Isometry3d& X_CW, const Uniforms& u);
  void ReadBack(const RenderRequest& request, RenderOutput& out);

  // Declared first so that it is destroyed last, after every GL object below.
  std::unique_ptr<internal::EglContext> context_;
  std::string description_;
  int msaa_samples_ = 0;
  std::unique_ptr<GlProgram> phong_;
  std::unique_ptr<GlProgram> geometry_;
  Uniforms phong_uniforms_;
  Uniforms geometry_uniforms_;
  internal::GlFramebuffer framebuffer_;
  internal::GlMeshCache meshes_;
  RenderTiming timing_;
  struct Sorted {
    const DrawItem* item;
    double key;  // drawn in increasing key order
  };
  std::vector<Sorted> opaque_;  // reused across frames
  std::vector<Sorted> translucent_;
};

RendererImpl::RendererImpl(const RendererParams& params)
    : context_(internal::EglContext::Create(ResolvePlatform(params))),
      msaa_samples_(params.msaa_samples) {
  GLint major = 0, minor = 0;
  TANDEM_GL(glGetIntegerv(GL_MAJOR_VERSION, &major));
  TANDEM_GL(glGetIntegerv(GL_MINOR_VERSION, &minor));
  if (major * 10 + minor < 33) {
    throw std::runtime_error("OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                             " context; 3.3 core is required (" + context_->description() + ")");
  }
  description_ =
      context_->description() + " / " + GlString(GL_RENDERER) + " / OpenGL " + GlString(GL_VERSION);
  phong_ = std::make_unique<GlProgram>("phong.vert", "phong.frag");
  geometry_ = std::make_unique<GlProgram>("phong.vert", "geometry.frag");
  phong_uniforms_ = FindUniforms(*phong_, true);
  geometry_uniforms_ = FindUniforms(*geometry_, false);
  framebuffer_.Resize(1, 1, msaa_samples_);  // checks msaa_samples early
  WarmUp();
}

void RendererImpl::WarmUp() {
  // llvmpipe compiles a shader variant per pipeline state at its first draw (~100 ms here);
  // doing it now keeps that off the first snapshot. Meshes made here die with this frame.
  const auto box = std::make_shared<const scene::TriMesh>(scene::MakeBox({1, 1, 1}));
  DrawItem opaque{box, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 3)), {1, 1, 1, 1}, false, 1};
  DrawItem translucent = opaque;
  translucent.X_WM = Eigen::Translation3d(0, 0, 2);
  translucent.rgba.w() = 0.5f;
  RenderRequest request;
  request.camera.intrinsics = CameraIntrinsics::FromHorizontalFov(16, 12, 1.0);
  RenderOutput out;
  Render({opaque, translucent}, request, out);
  request.want_color = false;
  Render({opaque, translucent}, request, out);
  meshes_.Trim();
  timing_ = RenderTiming{};
}

void RendererImpl::Render(const std::vector<DrawItem>& items, const RenderRequest& request,
                          RenderOutput& out) {
  ValidateRequest(request);
  const Clock::time_point t0 = Clock::now();
  framebuffer_.Resize(request.camera.intrinsics.width, request.camera.intrinsics.height,
                      msaa_samples_);
  BeginFrame(request);
  const bool shaded = request.want_color;
  const Uniforms& u = shaded ? phong_uniforms_ : geometry_uniforms_;
  SetFrameUniforms(request, u);
  const Eigen::Isometry3d X_CW = request.camera.X_WC.inverse();
  SortItems(items, X_CW);
  for (const Sorted& s : opaque_) {
    DrawOne(*s.item, X_CW, u);
  }
  if (!translucent_.empty()) {
    DrawTranslucent(X_CW, u);
  }
  TANDEM_GL(glBindVertexArray(0));
  framebuffer_.Resolve(request.want_color, request.want_depth, request.want_labels);
  TANDEM_GL(glFinish());
  timing_.draw_ms = MsSince(t0);
  const Clock::time_point t1 = Clock::now();
  ReadBack(request, out);
  timing_.readback_ms = MsSince(t1);
}

void RendererImpl::BeginFrame(const RenderRequest& request) {
  TANDEM_GL(glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.draw_framebuffer()));
  TANDEM_GL(glViewport(0, 0, framebuffer_.width(), framebuffer_.height()));
  // Targets nobody reads are neither cleared nor written.
  const GLenum buffers[3] = {request.want_color ? GLenum{GL_COLOR_ATTACHMENT0} : GLenum{GL_NONE},
                             request.want_depth ? GLenum{GL_COLOR_ATTACHMENT1} : GLenum{GL_NONE},
                             request.want_labels ? GLenum{GL_COLOR_ATTACHMENT2} : GLenum{GL_NONE}};
  TANDEM_GL(glDrawBuffers(3, buffers));
  TANDEM_GL(glEnable(GL_DEPTH_TEST));
  TANDEM_GL(glDepthFunc(GL_LESS));
  TANDEM_GL(glDepthMask(GL_TRUE));
  TANDEM_GL(glDisable(GL_CULL_FACE));  // open meshes from files show their inside
  const Eigen::Vector3f& bg = request.background_rgb;
  const GLfloat background[4] = {bg.x(), bg.y(), bg.z(), 1.0f};
  const GLfloat no_depth[4] = {0, 0, 0, 0};
  const GLuint no_label[4] = {0, 0, 0, 0};
  const GLfloat far_z = 1.0f;
  TANDEM_GL(glClearBufferfv(GL_COLOR, internal::kColorAttachment, background));
  TANDEM_GL(glClearBufferfv(GL_COLOR, internal::kDepthAttachment, no_depth));
  TANDEM_GL(glClearBufferuiv(GL_COLOR, internal::kLabelAttachment, no_label));
  TANDEM_GL(glClearBufferfv(GL_DEPTH, 0, &far_z));
}

void RendererImpl::SetFrameUniforms(const RenderRequest& request, const Uniforms& u) {
  TANDEM_GL(glUseProgram(request.want_color ? phong_->id() : geometry_->id()));
  const Eigen::Matrix4f clip_from_C = ClipFromCamera(request.camera);
  TANDEM_GL(glUniformMatrix4fv(u.clip_from_C, 1, GL_FALSE, clip_from_C.data()));
  if (!request.want_color) {
    return;
  }
  const Eigen::Vector3f light_dir_C =
      (request.camera.X_WC.linear().transpose().cast<float>() * request.light_dir_W).normalized();
  TANDEM_GL(glUniform3fv(u.light_dir_C, 1, light_dir_C.data()));
  TANDEM_GL(glUniform1f(u.ambient, request.ambient));
  TANDEM_GL(glUniform1i(u.texture_rgb, 0));
  TANDEM_GL(glActiveTexture(GL_TEXTURE0));
}

void RendererImpl::SortItems(const std::vector<DrawItem>& items, const Eigen::Isometry3d& X_CW) {
  opaque_.clear();
  translucent_.clear();
  for (const DrawItem& item : items) {
    if (!item.mesh || item.mesh->indices.empty()) {
      continue;
    }
    const GlMesh& gl = meshes_.Get(item.mesh);
    const double z_C = (X_CW * item.X_WM * gl.center_M.cast<double>()).z();
    // Opaque: near to far by the bounding sphere's far side, so that big backdrops (floor,
    // table) come last and most of their hidden fragments fail the early z-test unshaded.
    // Translucent: far to near by the center, so that overlapping items blend in order.
    if (item.rgba.w() < 1.0f) {
      translucent_.push_back({&item, -z_C});
    } else {
      opaque_.push_back({&item, z_C + gl.radius_m});
    }
  }
  const auto by_key = [](const Sorted& a, const Sorted& b) { return a.key < b.key; };
  std::sort(opaque_.begin(), opaque_.end(), by_key);
  std::sort(translucent_.begin(), translucent_.end(), by_key);
}

void RendererImpl::DrawOne(const DrawItem& item, const Eigen::Isometry3d& X_CW, const Uniforms& u) {
  const GlMesh& gl = meshes_.Get(item.mesh);
  // Composed in double, so that far-away world coordinates lose no precision.
  const Eigen::Matrix4f X_CM = (X_CW * item.X_WM).matrix().cast<float>();
  TANDEM_GL(glUniformMatrix4fv(u.X_CM, 1, GL_FALSE, X_CM.data()));
  TANDEM_GL(glUniform1ui(u.label, item.label));
  if (u.rgba >= 0) {
    const bool use_texture = item.textured && gl.texture != 0;
    TANDEM_GL(glUniform4fv(u.rgba, 1, item.rgba.data()));
    TANDEM_GL(glUniform1i(u.use_texture, use_texture ? 1 : 0));
    if (use_texture) {
      TANDEM_GL(glBindTexture(GL_TEXTURE_2D, gl.texture));
    }
  }
  TANDEM_GL(glBindVertexArray(gl.vao));
  TANDEM_GL(glDrawElements(GL_TRIANGLES, gl.index_count, GL_UNSIGNED_INT, nullptr));
}

void RendererImpl::DrawTranslucent(const Eigen::Isometry3d& X_CW, const Uniforms& u) {
  // Per item, far to near: a depth (and label) pass with color masked, then the color pass
  // at GL_LEQUAL, so only the item's nearest surface blends, once, whatever its winding.
  // Blending is on the color target only: depth and label come from the nearest surface.
  constexpr GLuint kColor = internal::kColorAttachment;
  TANDEM_GL(glEnablei(GL_BLEND, kColor));
  TANDEM_GL(glBlendFuncSeparatei(kColor, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE,
                                 GL_ONE_MINUS_SRC_ALPHA));
  for (const Sorted& s : translucent_) {
    TANDEM_GL(glColorMaski(kColor, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE));
    TANDEM_GL(glDepthFunc(GL_LESS));
    DrawOne(*s.item, X_CW, u);
    TANDEM_GL(glColorMaski(kColor, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE));
    TANDEM_GL(glDepthFunc(GL_LEQUAL));
    DrawOne(*s.item, X_CW, u);
  }
  TANDEM_GL(glDisablei(GL_BLEND, kColor));
  TANDEM_GL(glDepthFunc(GL_LESS));
}

void RendererImpl::ReadBack(const RenderRequest& request, RenderOutput& out) {
  const int w = framebuffer_.width(), h = framebuffer_.height();
  TANDEM_GL(glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.read_framebuffer()));
  TANDEM_GL(glPixelStorei(GL_PACK_ALIGNMENT, 1));
  // Outputs not asked for are emptied (their capacity is kept for the next frame).
  out.color.ResizeNoFill(request.want_color ? w : 0, request.want_color ? h : 0, 3);
  out.depth_m.ResizeNoFill(request.want_depth ? w : 0, request.want_depth ? h : 0, 1);
  out.labels.ResizeNoFill(request.want_labels ? w : 0, request.want_labels ? h : 0, 1);
  if (request.want_color) {
    TANDEM_GL(glReadBuffer(GL_COLOR_ATTACHMENT0));
    TANDEM_GL(glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, out.color.data()));
  }
  if (request.want_depth) {
    TANDEM_GL(glReadBuffer(GL_COLOR_ATTACHMENT1));
    TANDEM_GL(glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, out.depth_m.data()));
  }
  if (request.want_labels) {
    TANDEM_GL(glReadBuffer(GL_COLOR_ATTACHMENT2));
    TANDEM_GL(glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out.labels.data()));
  }
}

}  // namespace

std::unique_ptr<Renderer> Renderer::Create(const RendererParams& params) {
  return std::make_unique<RendererImpl>(params);
}

}  // namespace tandem::render

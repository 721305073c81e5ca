#pragma once
/** @file Off-screen rendering of color, metric depth and object labels with EGL + OpenGL. */

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/camera.h"
#include "common/image.h"
#include "scene/mesh.h"

namespace tandem::render {

/** One mesh instance to draw. */
struct DrawItem {
  scene::MeshPtr mesh;  // uploaded once per distinct mesh and cached by pointer
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  Eigen::Vector4f rgba{0.8f, 0.8f, 0.8f, 1.0f};  // a < 1 is drawn blended, after opaque items
  bool textured = false;  // sample mesh->texture (needs uvs) instead of rgba's color; falls
                          // back to rgba when the mesh has no texture. Alpha is rgba[3].
  uint16_t label = 0;     // written to the label image; 0 = none
};

/** What to produce for one view. Fewer outputs are cheaper (no readback for skipped ones). */
struct RenderRequest {
  CameraView camera;
  bool want_color = true;
  bool want_depth = true;
  bool want_labels = true;
  Eigen::Vector3f background_rgb{0.62f, 0.66f, 0.72f};
  /** Light direction in the world (pointing from the light), and ambient share 0..1. */
  Eigen::Vector3f light_dir_W{-0.3f, 0.2f, -1.0f};
  float ambient = 0.35f;
};

/**
 * Output buffers. Reused across calls: Render() resizes them only when the view size
 * changes, so steady-state rendering allocates nothing. Color is RGB8 with row 0 at the top;
 * depth_m is the z of the hit point in the camera frame (0 where nothing was hit);
 * labels hold DrawItem::label of the visible surface.
 */
struct RenderOutput {
  ImageRgb8 color;
  DepthImage depth_m;
  LabelImage labels;
};

/** Timing of the last Render() call, milliseconds. */
struct RenderTiming {
  double draw_ms = 0;      // submit + glFinish
  double readback_ms = 0;  // glReadPixels of the wanted outputs (no row flips are needed)
};

/** Which EGL platform / device to use. */
struct RendererParams {
  /**
   * "auto": an EGL device with a hardware driver if one exists, else Mesa's surfaceless
   * platform (llvmpipe on a CPU). "surfaceless" or "device" force one. TANDEM_EGL_PLATFORM
   * overrides this when set.
   */
  std::string platform = "auto";
  int msaa_samples = 0;  // 0 = none (cheaper on llvmpipe)
};

/**
 * An off-screen OpenGL renderer on its own EGL context (no window, no display server).
 * Threading: the context is bound to the thread that created the Renderer; every call must
 * come from that thread (use RenderThread to share it).
 * Throws std::runtime_error naming the EGL/GL call and its error code when the environment
 * cannot give a context.
 */
class Renderer {
 public:
  static std::unique_ptr<Renderer> Create(const RendererParams& params = {});
  virtual ~Renderer() = default;

  /**
   * Renders items from request.camera into out; reuses out's buffers. Outputs not wanted
   * are left empty (0 x 0). Items with a null or empty mesh are skipped. Throws
   * std::invalid_argument naming the field for a bad camera (intrinsics, near_m, far_m),
   * ambient or light_dir_W; std::runtime_error naming the GL call on a GL error.
   */
  virtual void Render(const std::vector<DrawItem>& items, const RenderRequest& request,
                      RenderOutput& out) = 0;
  virtual const RenderTiming& last_timing() const = 0;
  /** "EGL 1.5 surfaceless / Mesa llvmpipe (LLVM 15...)": for logs and /api state. */
  virtual std::string device_description() const = 0;
  /** Drops cached GPU buffers of meshes no longer referenced elsewhere. */
  virtual void TrimMeshCache() = 0;
  /** Number of meshes held on the GPU (for tests and stats). */
  virtual size_t cached_mesh_count() const = 0;
};

}  // namespace tandem::render

#pragma once
/** @file The simulated RGB-D camera: EGL rendering + the depth error model -> Snapshot. */

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "common/camera.h"
#include "common/snapshot.h"
#include "render/render_thread.h"
#include "render/renderer.h"
#include "sensor/depth_model.h"

namespace tandem::sensor {

/** A simulated camera's optics and depth errors. */
struct RgbdCameraParams {
  /** Default: a Kinect / Xtion, 640x480 with ~58 degrees horizontal field of view. */
  CameraIntrinsics intrinsics = CameraIntrinsics::FromHorizontalFov(640, 480, 58.0 * M_PI / 180);
  DepthNoiseParams noise;
  double near_m = 0.05;  ///< clip plane for rendering, m (> 0)
  double far_m = 12.0;   ///< clip plane for rendering, m (> near_m)

  /** The Kinect-like default. */
  static RgbdCameraParams Kinect();
  /**
   * The PR2's 5-megapixel Prosilica GC2450 (2448x2050, ~2.5x the Kinect's angular
   * resolution: 45 degrees horizontal); depth errors as a Kinect seen at that resolution.
   */
  static RgbdCameraParams Prosilica5Mp();
  /** A camera of width x height with the Kinect's field of view. Throws invalid_argument. */
  static RgbdCameraParams WithSize(int width, int height);
};

/** Where the time of one capture went, milliseconds. */
struct CaptureTiming {
  double render_ms = 0;    ///< draw + glFinish on the render thread
  double readback_ms = 0;  ///< glReadPixels of color, depth and labels
  double noise_ms = 0;     ///< depth error model
  double cloud_ms = 0;     ///< organized cloud
  double total_ms = 0;     ///< wall time of Capture(), including queueing on the render thread
};

/**
 * Captures snapshots from the renderer. Threading: any thread; rendering is serialised on
 * the RenderThread, the error model and the cloud run on the caller's thread.
 */
class SimulatedRgbdCamera {
 public:
  /** Throws std::invalid_argument for invalid params. `render` must outlive this. */
  SimulatedRgbdCamera(render::RenderThread& render, const RgbdCameraParams& params);

  /**
   * Renders `items` from X_WC and applies the depth model (unless `noise` is false or the
   * params disable it) with `seed`. translucent_by_label[label] marks glass-like surfaces;
   * label_names become the snapshot's. The snapshot's id is left empty for the caller.
   */
  Snapshot Capture(const std::vector<render::DrawItem>& items, const Eigen::Isometry3d& X_WC,
                   const std::vector<bool>& translucent_by_label,
                   const std::vector<std::string>& label_names, bool noise, uint64_t seed,
                   CaptureTiming* timing = nullptr) const;

  const RgbdCameraParams& params() const { return params_; }

 private:
  render::RenderThread& render_;
  RgbdCameraParams params_;
};

}  // namespace tandem::sensor

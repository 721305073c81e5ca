#pragma once
/**
 * @file The error model of a structured-light RGB-D camera (Kinect v1 / Asus Xtion class),
 * applied to a perfect rendered depth image so that simulated snapshots carry the errors a
 * real sensor makes: axial noise growing with z^2, disparity quantisation (steps growing with
 * z^2), a range window, missing depth at depth edges (projector shadow on one side plus random
 * dropouts next to edges), few and noisy readings on translucent surfaces, and dropouts at
 * grazing incidence. See README.md for the sources of the numbers.
 */

#include <cstdint>
#include <vector>

#include "common/image.h"

namespace tandem::sensor {

/**
 * Parameters of the depth error model. Defaults are those of a Kinect v1 at 640x480
 * (Khoshelham & Elberink 2012; Nguyen, Izadi & Lovell 2012; see README.md).
 *
 * The model works in the sensor's native disparity space: a true depth z maps to the
 * disparity d = native_focal_px * baseline_m / z (pixels of the native 640-wide IR image),
 * Gaussian noise is added to d, d is rounded to multiples of disparity_step_px, and mapped
 * back to z. To first order this gives an axial noise sigma(z) = axial_noise_k_per_m * z^2 and
 * a quantisation step dz(z) = disparity_step_px * z^2 / (native_focal_px * baseline_m).
 */
struct DepthNoiseParams {
  /** false = perfect sensor: ApplyDepthModel leaves the image untouched. */
  bool enabled = true;

  // --- Geometry of the projector / IR camera pair.
  /** Projector-to-camera baseline, meters (Kinect v1: 0.075). Must be > 0. */
  double baseline_m = 0.075;
  /** Focal length of the native depth camera, pixels at native_width_px (Kinect v1: ~580). */
  double native_focal_px = 580.0;
  /** Width of the native depth image, pixels; used to scale disparities to the output size. */
  int native_width_px = 640;
  /**
   * Focal length of the image the model is applied to, pixels. 0 = derive it as
   * native_focal_px * image width / native_width_px (the same field of view as the native
   * sensor). Set it to the snapshot's fx_px when the field of view differs.
   */
  double image_focal_px = 0.0;

  // --- Noise and quantisation.
  /**
   * Axial noise coefficient k in sigma(z) = k * z^2, 1/m. Kinect v1 measurements give
   * 1.2e-3 .. 2.85e-3 (Nguyen 2012: ~1.9e-3 beyond 1 m; Khoshelham 2012: ~4 cm at 5 m).
   * 0 disables the noise (quantisation still applies). Range [0, 0.05].
   */
  double axial_noise_k_per_m = 1.5e-3;
  /** Disparity quantisation step, native pixels (Kinect v1: 1/8 sub-pixel). 0 disables. */
  double disparity_step_px = 0.125;

  // --- Range.
  /** Readings nearer than this are missing, meters (Kinect v1: ~0.45). */
  double min_range_m = 0.45;
  /** Readings farther than this are missing, meters (Kinect v1: 4.0 .. 5.0). */
  double max_range_m = 4.5;

  // --- Missing depth at depth edges.
  /** Model the projector's shadow band: background next to a near object is not lit. */
  bool projector_shadow = true;
  /**
   * Side of the camera the projector sits on along image +x: +1 (Kinect v1, the shadow
   * band falls on the left (-u) side of near objects) or -1 (mirrored).
   */
  int projector_side = +1;
  /** A neighbour whose true depth differs by more than this marks an edge pixel, meters. */
  double edge_jump_m = 0.03;
  /** Half size of the edge neighbourhood, pixels (1 = 3x3). Range [1, 5]. */
  int edge_radius_px = 1;
  /** Probability that an edge pixel loses its reading. Range [0, 1]. */
  double edge_dropout_prob = 0.5;
  /** Probability that any other pixel loses its reading (speckle). Range [0, 1]. */
  double random_dropout_prob = 0.002;

  // --- Surfaces.
  /** Fraction of readings kept on translucent surfaces (glass). Range [0, 1]. */
  double translucent_keep_fraction = 0.05;
  /** Extra Gaussian noise on the translucent readings that remain, meters (added in z). */
  double translucent_noise_sigma_m = 0.01;
  /**
   * Incidence angle (between the view ray and the surface normal, estimated from the depth
   * gradient) above which readings drop, degrees; dropout probability ramps linearly from 0
   * here to 1 at 90 degrees. >= 90 disables.
   */
  double grazing_start_deg = 80.0;

  /** Throws std::invalid_argument naming the first field that is out of range. */
  void Validate() const;
};

/** The model's first-order error figures at one depth, for tests and for documentation. */
struct DepthErrorAt {
  double noise_sigma_m = 0;  ///< sigma of the Gaussian noise, k * z^2
  double quant_step_m = 0;   ///< spacing of the representable depths near z
  /**
   * Expected standard deviation of (measured - true): sqrt(noise^2 + step^2 / 12). Exact to
   * within ~1% while noise_sigma_m >= quant_step_m / 2 (the noise dithers the quantiser);
   * below that the error depends on where z falls between two steps.
   */
  double total_sigma_m = 0;
};

/** The error figures of `params` at true depth z_m > 0 (enabled or not). */
DepthErrorAt DepthErrorModel(const DepthNoiseParams& params, double z_m);

/**
 * Applies the error model in place to `depth_m` (meters, 0 = no reading), as seen through a
 * camera of `depth_m`'s size. `labels` (same size, or empty for "all opaque") and
 * `translucent_by_label[label]` say which pixels see translucent surfaces; labels beyond the
 * vector's end are opaque. Deterministic for a given seed (a counter-based hash RNG per
 * pixel, so the result does not depend on evaluation order). Does nothing when
 * params.enabled is false. Throws std::invalid_argument for invalid params or a labels
 * image of another size. Allocates two bytes per pixel of scratch per call.
 */
void ApplyDepthModel(const DepthNoiseParams& params, const LabelImage& labels,
                     const std::vector<bool>& translucent_by_label, uint64_t seed,
                     DepthImage& depth_m);

}  // namespace tandem::sensor

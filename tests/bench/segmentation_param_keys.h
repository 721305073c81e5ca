#pragma once
// `--set key=value` for the segmentation benchmarks: every SegmentationParams field by name.
#include <string>

#include "perception/segmentation_params.h"

namespace tandem::bench {

/** Sets params' field `key` to `value`; false for an unknown key. */
inline bool SetSegmentationParam(perception::SegmentationParams* p, const std::string& key,
                                 double value) {
  const int i = static_cast<int>(value);
  if (key == "gmm_components")
    p->gmm_components = i;
  else if (key == "iterations")
    p->iterations = i;
  else if (key == "convergence_fraction")
    p->convergence_fraction = value;
  else if (key == "smoothness")
    p->smoothness = value;
  else if (key == "range_smoothness")
    p->range_smoothness = value;
  else if (key == "color_variance_floor")
    p->color_variance_floor = value;
  else if (key == "color_mixture_cost")
    p->color_mixture_cost = value != 0;
  else if (key == "range_bin_m")
    p->range_bin_m = value;
  else if (key == "range_prior_count")
    p->range_prior_count = value;
  else if (key == "coarse_target_px")
    p->coarse_target_px = i;
  else if (key == "fine_max_px")
    p->fine_max_px = i;
  else if (key == "fine_iterations")
    p->fine_iterations = i;
  else if (key == "refine_model_iterations")
    p->refine_model_iterations = i;
  else if (key == "defer_fine_level")
    p->defer_fine_level = value != 0;
  else if (key == "max_background_samples")
    p->max_background_samples = i;
  else if (key == "background_band")
    p->background_band = value;
  else if (key == "far_background_weight")
    p->far_background_weight = value;
  else if (key == "empty_retry") {  // 0 = none; s = retry at gamma * s, then * s^2
    p->empty_retry_boundary_scales.clear();
    if (value > 0) p->empty_retry_boundary_scales = {value, value * value};
  } else if (key == "depth_reliability")
    p->depth_reliability = value != 0;
  else if (key == "support_weight")
    p->support_weight = value;
  else if (key == "above_support_weight")
    p->above_support_weight = value;
  else if (key == "range_sum")
    p->range_sum = value != 0;
  else if (key == "depth_led_boundary")
    p->depth_led_boundary = value != 0;
  else if (key == "color_weight")
    p->color_weight = value;
  else if (key == "range_weight")
    p->range_weight = value;
  else if (key == "crossing_weight")
    p->crossing_weight = value;
  else if (key == "color_range_starts_with_range")
    p->color_range_starts_with_range = value != 0;
  else if (key == "crease_sigmas")
    p->crease_sigmas = value;
  else if (key == "crossing_outside_fraction")
    p->crossing_outside_fraction = value;
  else if (key == "seed_radius_px")
    p->seed_radius_px = value;
  else if (key == "seed_weight")
    p->seed_weight = value;
  else if (key == "seed_color_cost")
    p->seed_color_cost = value;
  else if (key == "seed_depth_cost")
    p->seed_depth_cost = value;
  else
    return false;
  return true;
}

}  // namespace tandem::bench

#pragma once
/** @file A snapshot: one RGB-D frame with everything later stages need, from any source. */

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/camera.h"
#include "common/image.h"
#include "common/point_cloud.h"

namespace tandem {

/**
 * One RGB-D frame. color, depth_m and labels share the intrinsics' size. The cloud is
 * organized (one point per pixel) in the camera's optical frame C; X_WC places it in the
 * world. Labels exist only for simulated frames; label_names[k] names label k (0 = "").
 * A value: cheap to move, and every later stage reads it without caring about the source.
 */
struct Snapshot {
  std::string id;            // unique, e.g. "snap-000042"; set by whoever stores it
  int64_t time_unix_ms = 0;  // when it was taken
  std::string source;        // "sim" or "recorded:<path>"
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  ImageRgb8 color;     // 3 channels
  DepthImage depth_m;  // 0 = no reading
  std::optional<LabelImage> labels;
  std::vector<std::string> label_names;
  OrganizedCloud cloud_C;
};

/**
 * Builds the organized cloud of color + depth (0 depth -> NaN point) in frame C.
 * Reuses `cloud`'s buffer. Throws std::invalid_argument if sizes disagree with intrinsics.
 */
void BuildOrganizedCloud(const ImageRgb8& color, const DepthImage& depth_m,
                         const CameraIntrinsics& intrinsics, OrganizedCloud& cloud);

}  // namespace tandem

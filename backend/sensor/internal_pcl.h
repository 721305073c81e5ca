#pragma once
/**
 * @file PCD reading through PCL, returned as plain values. Only internal_pcl.cc includes PCL,
 * so the rest of the module (and its users) compile without PCL's headers.
 */

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/image.h"
#include "common/point_cloud.h"

namespace tandem::sensor::internal {

/** What a PCD file's header says, without reading its points. */
struct PcdHeader {
  int width = 0;
  int height = 0;
  std::vector<std::string> fields;
};

/** The points of an organized PCD: xyz (+ color, + label when the file has them). */
struct PcdFrame {
  OrganizedCloud cloud;  // as stored: NaN for invalid points, color kept for every point
  bool has_color = false;
  std::optional<LabelImage> labels;  // from a "label" field (e.g. mOSD ground truth)
};

/** Reads only the header. Throws std::runtime_error naming the file if it is not a PCD. */
PcdHeader ReadPcdHeader(const std::filesystem::path& path);

/**
 * Reads an organized PCD (any DATA kind PCL reads: ascii, binary, binary_compressed) with
 * fields x y z (FLOAT32) and optionally rgb (FLOAT32 bits of 0x00RRGGBB) or rgba (UINT32),
 * and label (an unsigned integer field). Throws std::runtime_error naming the file and the
 * field: missing file, HEIGHT 1 (unorganized), missing or mistyped x/y/z, label > 65535.
 */
PcdFrame ReadOrganizedPcd(const std::filesystem::path& path);

}  // namespace tandem::sensor::internal

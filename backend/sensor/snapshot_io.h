#pragma once
/** @file Snapshots as files (for the store, the CLI and screenshot tests) and as PCD bytes. */

#include <cstdint>
#include <filesystem>
#include <vector>

#include "common/point_cloud.h"
#include "common/snapshot.h"

namespace tandem::sensor {

/** How WriteSnapshotFiles writes. */
struct SnapshotWriteParams {
  /** zlib level of the PNGs, 0..9 (1 is ~10x faster than 6 at a slightly larger file). */
  int png_level = 1;
  /** Depth range of depth_color.png, meters; max_m <= min_m = the valid depths' own range. */
  double depth_color_min_m = 0.0;
  double depth_color_max_m = 0.0;
  /** Write cloud.pcd (the largest file: 16 bytes per pixel). */
  bool write_cloud = true;
};

/**
 * Writes a snapshot into `dir` (created if missing):
 *   color.png        8-bit RGB
 *   depth.png        16-bit gray, depth in millimetres (rounded), 0 = no reading
 *   depth_color.png  FalseColorDepth, black = no reading
 *   labels.png       LabelColors (only with labels)
 *   labels16.png     16-bit raw label ids (only with labels)
 *   cloud.pcd        EncodeCloudPcd (binary, organized, x y z rgb)
 *   snapshot.json    {"id", "time_unix_ms", "source", "intrinsics", "X_WC", "label_names",
 *                     "has_labels", "files"}
 * Each file is written atomically; snapshot.json goes last, so a folder with a snapshot.json
 * is complete. If snapshot.cloud_C does not match the image size it is built from color and
 * depth. Throws std::invalid_argument for inconsistent sizes, std::runtime_error naming the
 * file on I/O errors.
 */
void WriteSnapshotFiles(const Snapshot& snapshot, const std::filesystem::path& dir,
                        const SnapshotWriteParams& params = {});

/**
 * Reads a folder written by WriteSnapshotFiles. depth_m comes from cloud.pcd's z when the
 * cloud is there (exact floats), else from depth.png (millimetres); the cloud from cloud.pcd,
 * else built from color and depth. Throws std::runtime_error naming the missing or bad file.
 */
Snapshot ReadSnapshotFiles(const std::filesystem::path& dir);

/**
 * Encodes an organized cloud as a PCD v0.7 file, DATA binary, FIELDS x y z rgb (TYPE F F F F,
 * rgb holding the bits of 0x00RRGGBB as PCL expects), WIDTH x HEIGHT kept, NaN points kept.
 */
std::vector<uint8_t> EncodeCloudPcd(const OrganizedCloud& cloud_C);
/** EncodeCloudPcd of the snapshot's cloud (built from color + depth if cloud_C is empty). */
std::vector<uint8_t> EncodeCloudPcd(const Snapshot& snapshot);

/** Depth in millimetres (rounded, saturated at 65535; 0 = no reading), as depth.png stores it. */
ImageU16 DepthToMillimetres(const DepthImage& depth_m);

}  // namespace tandem::sensor

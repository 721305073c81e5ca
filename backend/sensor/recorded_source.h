#pragma once
/**
 * @file Recorded RGB-D frames replayed as Snapshots: color image + 16-bit depth PNG +
 * intrinsics JSON, or an organized PCD (e.g. PCL's Kinect captures, mOSD tabletop scenes).
 * Every later stage works on these exactly as on simulated snapshots.
 */

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "common/camera.h"
#include "common/point_cloud.h"
#include "common/snapshot.h"

namespace tandem::sensor {

/** Result of fitting pinhole intrinsics to an organized cloud. */
struct IntrinsicsFit {
  CameraIntrinsics intrinsics;
  double rms_residual_px = 0;  ///< RMS of (u - fx x/z - cx, v - fy y/z - cy) over used points
  size_t points_used = 0;
};

/**
 * Recovers pinhole intrinsics from an organized cloud in its camera's optical frame by least
 * squares on u = fx * x/z + cx and v = fy * y/z + cy over the valid points (z > 0).
 * Throws std::runtime_error if fewer than 100 points are valid or either fit is degenerate.
 */
IntrinsicsFit FitIntrinsics(const OrganizedCloud& cloud_C);

/**
 * Loads a color image (PNG or JPEG), a 16-bit gray depth PNG in millimetres (0 = no reading)
 * and an intrinsics JSON file ({"width", "height", "fx_px", "fy_px", "cx_px", "cy_px"}, with an
 * optional "X_WC": {"xyz": [..], "quat_wxyz": [..]}). Builds the organized cloud.
 * source = "recorded:<depth path>"; id empty, time_unix_ms 0.
 * Throws std::runtime_error naming the file (and field) that is missing, unreadable or whose
 * size disagrees with the intrinsics.
 */
Snapshot LoadRgbdFrame(const std::filesystem::path& color_path,
                       const std::filesystem::path& depth_png_path,
                       const std::filesystem::path& intrinsics_json_path);

/**
 * Loads an organized PCD (see internal_pcl.h for the fields read). The points are taken to
 * be in the camera's optical frame (x right, y down, z forward), as OpenNI drivers write
 * them; intrinsics come from FitIntrinsics, depth_m is z (0 where NaN), color from the rgb or
 * rgba field (gray 128 if there is none), labels from a "label" field when present
 * (label_names "label_<k>"). The file's VIEWPOINT is ignored (PCL tools write a flipped one),
 * so X_WC is the identity. Throws std::runtime_error naming the file: missing, unorganized,
 * missing field, or a cloud that is not a pinhole projection (fit residual > 2 px).
 */
Snapshot LoadOrganizedPcd(const std::filesystem::path& pcd_path);

/** One replayable frame found by RecordedSource. */
struct RecordedFrame {
  std::string name;           ///< file or folder stem, for logs and the UI
  std::filesystem::path pcd;  ///< set for a PCD frame; else the three below
  std::filesystem::path color;
  std::filesystem::path depth;
  std::filesystem::path intrinsics;
};

/**
 * Replays the recorded frames of a folder, cycling through them in name order:
 *  - `*.pcd` files with HEIGHT > 1 (unorganized ones are skipped and listed in skipped()),
 *  - `<stem>_depth.png` with `<stem>_color.png|jpg` and `<stem>_intrinsics.json` (or one
 *    `intrinsics.json` for the whole folder),
 *  - sub-folders with `depth.png`, `color.png|jpg` and `intrinsics.json` or `snapshot.json`
 *    (so a folder written by WriteSnapshotFiles replays as it was taken).
 * A single file path (.pcd) makes a one-frame source.
 * Threading: Load() and frames() are safe from any thread; Next() too (an atomic cursor).
 */
class RecordedSource {
 public:
  /** Lists the frames. Throws std::runtime_error if the path does not exist or has none. */
  explicit RecordedSource(const std::filesystem::path& dir_or_file);

  size_t frame_count() const { return frames_.size(); }
  const std::vector<RecordedFrame>& frames() const { return frames_; }
  /** Files that looked like frames but cannot be replayed, each with the reason. */
  const std::vector<std::string>& skipped() const { return skipped_; }

  /** Loads frame i (0-based); id empty, time_unix_ms 0. Throws std::out_of_range. */
  Snapshot Load(size_t i) const;
  /** Loads the next frame (wrapping around) and stamps time_unix_ms with the system clock. */
  Snapshot Next();

 private:
  void ScanFolder(const std::filesystem::path& dir);
  void AddPcd(const std::filesystem::path& path);

  std::vector<RecordedFrame> frames_;
  std::vector<std::string> skipped_;
  std::atomic<size_t> cursor_{0};
};

}  // namespace tandem::sensor

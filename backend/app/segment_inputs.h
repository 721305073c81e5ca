#pragma once
/** @file The inputs `tandem segment` and `tandem select` share: a frame, rectangle, strokes. */

#include <vector>

#include "app/cli_args.h"
#include "common/snapshot.h"
#include "perception/segmentation_types.h"

namespace tandem::app {

/** Declares --snapshot, --color, --depth, --intrinsics, --cloud, --rect, --strokes, --mode. */
void AddSegmentOptions(CliArgs& args);

/** A frame and the segmentation request read from the command line. */
struct SegmentInputs {
  /**
   * color always; depth_m, cloud_C, intrinsics and X_WC when depth was given (X_WC from the
   * intrinsics JSON's "X_WC" or snapshot.json; identity for a PCD). depth_m is empty when
   * there is no valid depth.
   */
  Snapshot frame;
  perception::SegmentationRequest request;
};

/**
 * Reads the frame from --snapshot DIR (a folder `tandem snapshot` wrote), --cloud PCD
 * [--color], --color --depth --intrinsics, or --color alone; then --rect (required unless
 * `rect_required` is false), --strokes and --mode (default color+range with depth, else
 * color). Throws UsageError for missing or conflicting options, std::runtime_error naming a
 * bad file.
 */
SegmentInputs LoadSegmentInputs(const CliArgs& args, bool rect_required = true);

}  // namespace tandem::app

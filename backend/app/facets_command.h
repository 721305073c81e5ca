#pragma once
/** @file `tandem facets`: facet detection (paper 001, section 4) on a recorded frame. */

#include <string>
#include <vector>

namespace tandem::app {

/** Usage of `tandem facets`. */
extern const char* const kFacetsUsage;

/**
 * `tandem facets --cloud PCD | --color IMG --depth PNG --intrinsics JSON | --snapshot DIR
 * --out DIR [--depth-jump-m X] [--min-facet-px N] [--normals pca|pcl]`: detects the facets
 * of the frame, assesses their actions (default gripper limits, no reach test) and writes
 * into DIR depth_edges.png, normals.png, overlay.png, mean_shift.png, facets_color.png (each
 * facet in its own color over the gray image, COG dots), facets.png (16-bit labels, 0 = no
 * facet) and facets.json (app/wire_facets.h). Prints a one-line summary; returns kExitOk.
 * Throws UsageError for bad or missing options (exit 2) and std::runtime_error for an
 * unreadable or unorganized input (exit 1, e.g. mOSD's test43).
 */
int RunFacetsCommand(const std::vector<std::string>& args);

}  // namespace tandem::app

#pragma once
/**
 * @file The steps of facet detection (paper 001, section 4.1), each on FacetImages' buffers:
 * points, depth discontinuities, normals (own PCA window or PCL), overlay, mean shift and
 * regions. facets.cc chains them; tests and the benchmark may call them one by one.
 */

#include <Eigen/Geometry>
#include <optional>

#include "common/camera.h"
#include "common/image.h"
#include "perception/facets.h"

namespace tandem::perception::internal {

/** Back-projects depth_m (0 = none) to scratch.points_C (3 channels, z 0 where none). */
void ComputePoints(const DepthImage& depth_m, const CameraIntrinsics& intrinsics,
                   FacetScratch& scratch);

/** images.depth_edges: 255 where the largest depth change to the 8 neighbours reaches
 * depth_jump_m or the pixel (or a neighbour) has no depth. */
void ComputeDepthEdges(const DepthImage& depth_m, double depth_jump_m, ImageRgb8& depth_edges);

/**
 * PCA normals of (2 r + 1)^2 windows into scratch.normals_C, toward the camera, leaving out
 * window points farther than max_depth_diff_m in z from the center. Windows whose z range
 * stays within that (nearly all) use running box sums, O(1) per pixel; the others are summed
 * point by point. Needs ComputePoints first.
 */
void ComputePcaNormals(int radius_px, double max_depth_diff_m, FacetScratch& scratch);

/**
 * PCL's IntegralImageNormalEstimation (COVARIANCE_MATRIX) into scratch.normals_C: smoothing
 * window 2 r + 1, depth change factor chosen so that PCL's border threshold is
 * max_depth_diff_m at 1 m. Allocates a PCL cloud per call. Needs ComputePoints first.
 */
void ComputePclNormals(int radius_px, double max_depth_diff_m, FacetScratch& scratch);

/** normals_rgb = 255 (n + 1) / 2 (black without normal); overlay = it with edges black. */
void ComputeNormalImages(const FacetScratch& scratch, const ImageRgb8& depth_edges,
                         ImageRgb8& normals_rgb, ImageRgb8& overlay);

/**
 * Shrinks the overlay by params.mean_shift_downscale (a block with any edge or normal-less
 * pixel becomes an edge, others the mean color), runs cv::pyrMeanShiftFiltering on it and
 * writes the filtered image back at full resolution into images.mean_shift.
 */
void MeanShift(const FacetParams& params, FacetImages& images);

/**
 * Connected regions of similar filtered color on the shrunk image (4-neighbours, every
 * channel within region_color_tolerance, edges excluded), grown back to full resolution
 * (non-edge pixels with a normal), regions under min_facet_px dropped, the rest labelled
 * 1..N largest first (at most max_facets) into images.labels. Returns N.
 */
int ExtractRegions(const FacetParams& params, FacetImages& images);

/**
 * RANSAC plane (PCL SACSegmentation, fixed seed) of the points of points_C (3 channels, z 0
 * = none) sampled every `stride` pixels, oriented toward the camera, in W. nullopt if fewer
 * than min_inliers points of the whole image lie within distance_m.
 */
std::optional<SupportSurface> FitPlaneRansac(const Image<float>& points_C,
                                             const Eigen::Isometry3d& X_WC, double distance_m,
                                             int min_inliers);

}  // namespace tandem::perception::internal

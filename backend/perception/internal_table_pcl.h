#pragma once
/** @file The PCL steps of AnalyseTable (internal_table_pcl.cc includes PCL, nothing else does). */

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/point_cloud.h"
#include "perception/table_scene.h"

namespace tandem::perception::internal {

/** A plane of PCL's organized multi-plane segmentation, in the camera frame C. */
struct OrganizedPlane {
  Eigen::Vector4d coeff_C = Eigen::Vector4d::Zero();  ///< n . p + d = 0, d > 0 (camera above)
  std::vector<int> inliers;                           ///< pixel indices
};

struct OrganizedPlanes {
  std::vector<OrganizedPlane> planes;
  double normals_ms = 0, planes_ms = 0;
};

/** Integral-image normals and OrganizedMultiPlaneSegmentation (Trevor et al. 2013) with
 * min_inliers already scaled to the frame. */
OrganizedPlanes FindOrganizedPlanes(const OrganizedCloud& cloud_C, const TableSceneParams& params,
                                    int min_inliers);

/**
 * OrganizedConnectedComponentSegmentation with a depth-dependent EuclideanClusterComparator
 * over the pixels where keep[i] != 0 (the others are holes). Returns the components' pixel
 * indices with [min_points, max_points] points.
 */
std::vector<std::vector<int>> EuclideanComponents(const OrganizedCloud& cloud_C,
                                                  const std::vector<uint8_t>& keep,
                                                  double distance_m, int min_points,
                                                  int max_points);

}  // namespace tandem::perception::internal

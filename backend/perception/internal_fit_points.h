#pragma once
/**
 * @file The first steps of FitObject (object_fitter.cc): the mask's 3D points in W, the support
 * plane around them (RANSAC) and the cleaned object points (voxel thinning, support removal,
 * largest cluster, statistical outliers). Internal: includes PCL.
 */

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/image.h"
#include "common/snapshot.h"
#include "perception/object_fitter.h"

namespace tandem::perception::internal {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/** The valid points of `snapshot.cloud_C` under the nonzero pixels of `mask`, in W; `box` is
 * extended by every masked pixel (valid point or not). The mask must match the cloud's size. */
Cloud::Ptr MaskPoints(const Snapshot& snapshot, const Image<uint8_t>& mask,
                      Eigen::AlignedBox2i& box);

/** RANSAC for a near-horizontal plane in a band of `p.support_band_px` pixels around `box`
 * (unmasked valid points only); nullopt when too few points or inliers, or too tilted. */
std::optional<SupportPlane> FindSupport(const Snapshot& snap, const Image<uint8_t>& mask,
                                        const Eigen::AlignedBox2i& box, const ObjectFitParams& p);

/** Voxel thinning, removal of the points within `p.support_distance_m` of `support` (when not
 * null), the largest Euclidean cluster, statistical outliers. */
std::vector<Eigen::Vector3f> CleanPoints(const Cloud::Ptr& raw, const SupportPlane* support,
                                         const ObjectFitParams& p);

}  // namespace tandem::perception::internal

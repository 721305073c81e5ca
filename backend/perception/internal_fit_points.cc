// The object's points for FitObject: mask -> points in W, support plane, cleaning.
#include "perception/internal_fit_points.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::perception::internal {
namespace {

std::vector<Eigen::Vector3f> FromCloud(const Cloud& cloud) {
  std::vector<Eigen::Vector3f> points(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) points[i] = cloud[i].getVector3fMap();
  return points;
}

}  // namespace

Cloud::Ptr MaskPoints(const Snapshot& snapshot, const Image<uint8_t>& mask,
                      Eigen::AlignedBox2i& box) {
  auto raw = pcl::make_shared<Cloud>();
  const auto& cloud_C = snapshot.cloud_C;
  const Eigen::Isometry3f X_WC = snapshot.X_WC.cast<float>();
  for (int v = 0; v < mask.height(); ++v) {
    for (int u = 0; u < mask.width(); ++u) {
      if (mask.at(u, v) == 0) continue;
      box.extend(Eigen::Vector2i(u, v));
      const PointXyzRgb& q = cloud_C.at(u, v);
      if (!q.valid()) continue;
      pcl::PointXYZ w;
      w.getVector3fMap() = X_WC * Eigen::Vector3f(q.x, q.y, q.z);
      raw->push_back(w);
    }
  }
  return raw;
}

// RANSAC for a near-horizontal plane in a band of pixels around the mask's bounding box.
std::optional<SupportPlane> FindSupport(const Snapshot& snap, const Image<uint8_t>& mask,
                                        const Eigen::AlignedBox2i& box, const ObjectFitParams& p) {
  const int band = p.support_band_px;
  const int u0 = std::max(0, box.min().x() - band), v0 = std::max(0, box.min().y() - band);
  const int u1 = std::min(mask.width() - 1, box.max().x() + band);
  const int v1 = std::min(mask.height() - 1, box.max().y() + band);
  const int area = (u1 - u0 + 1) * (v1 - v0 + 1);
  const int stride = std::max(1, static_cast<int>(std::sqrt(area / 20000.0)));
  auto cloud = pcl::make_shared<Cloud>();
  const Eigen::Isometry3f X_WC = snap.X_WC.cast<float>();
  for (int v = v0; v <= v1; v += stride) {
    for (int u = u0; u <= u1; u += stride) {
      const PointXyzRgb& q = snap.cloud_C.at(u, v);
      if (mask.at(u, v) != 0 || !q.valid()) continue;
      pcl::PointXYZ w;
      w.getVector3fMap() = X_WC * Eigen::Vector3f(q.x, q.y, q.z);
      cloud->push_back(w);
    }
  }
  if (cloud->size() < 100) return std::nullopt;
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f::UnitZ());
  seg.setEpsAngle(p.support_max_tilt_deg * M_PI / 180);
  seg.setDistanceThreshold(p.support_distance_m);
  seg.setMaxIterations(300);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coef;
  seg.segment(inliers, coef);
  if (inliers.indices.size() < 100 || coef.values.size() != 4) return std::nullopt;
  Eigen::Vector4d c(coef.values[0], coef.values[1], coef.values[2], coef.values[3]);
  c /= c.head<3>().norm();
  if (c.z() < 0) c = -c;
  if (std::acos(std::min(1.0, c.z())) > p.support_max_tilt_deg * M_PI / 180 + 1e-6)
    return std::nullopt;
  return SupportPlane{c.head<3>(), -c.w()};
}

// Voxel thinning, support removal, the largest cluster, statistical outliers.
std::vector<Eigen::Vector3f> CleanPoints(const Cloud::Ptr& raw, const SupportPlane* support,
                                         const ObjectFitParams& p) {
  Cloud::Ptr cloud = raw;
  if (p.voxel_m > 0) {
    auto thin = pcl::make_shared<Cloud>();
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setLeafSize(p.voxel_m, p.voxel_m, p.voxel_m);
    grid.setInputCloud(cloud);
    grid.filter(*thin);
    cloud = thin;
  }
  if (support != nullptr) {
    auto above = pcl::make_shared<Cloud>();
    const Eigen::Vector3f n = support->normal_W.cast<float>();
    for (const auto& q : *cloud)
      if (n.dot(q.getVector3fMap()) - support->offset_m > p.support_distance_m) above->push_back(q);
    cloud = above;
  }
  if (cloud->size() < 3) return FromCloud(*cloud);
  {
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(p.cluster_tolerance_m);
    ec.setMinClusterSize(1);
    ec.setMaxClusterSize(std::numeric_limits<int>::max());
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);  // sorted by size, largest first
    if (!clusters.empty()) {
      auto largest = pcl::make_shared<Cloud>(*cloud, clusters[0].indices);
      cloud = largest;
    }
  }
  if (static_cast<int>(cloud->size()) > p.outlier_neighbors + 1) {
    auto kept = pcl::make_shared<Cloud>();
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setMeanK(p.outlier_neighbors);
    sor.setStddevMulThresh(p.outlier_stddev);
    sor.setInputCloud(cloud);
    sor.filter(*kept);
    cloud = kept;
  }
  return FromCloud(*cloud);
}

}  // namespace tandem::perception::internal

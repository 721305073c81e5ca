// The PCL parts of AnalyseTable (paper 002, section 5.1, after Trevor et al. 2013): integral-
// image normals, organized multi-plane segmentation, and organized connected components under
// a Euclidean comparator. PCL headers are included here only.
#include "perception/internal_table_pcl.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>

#include <cmath>
#include <limits>
#include <memory>

#include "common/stopwatch.h"

namespace tandem::perception::internal {
namespace {

std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> ToPcl(const OrganizedCloud& c,
                                                      const std::vector<uint8_t>* keep) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(c.width, c.height);
  for (size_t i = 0; i < c.points.size(); ++i) {
    const PointXyzRgb& p = c.points[i];
    pcl::PointXYZ& q = (*cloud)[i];
    const bool ok = p.valid() && (keep == nullptr || (*keep)[i] != 0);
    q.x = ok ? p.x : nan;
    q.y = ok ? p.y : nan;
    q.z = ok ? p.z : nan;
  }
  cloud->is_dense = false;
  return cloud;
}

}  // namespace

OrganizedPlanes FindOrganizedPlanes(const OrganizedCloud& cloud_C, const TableSceneParams& params,
                                    int min_inliers) {
  OrganizedPlanes out;
  Stopwatch clock;
  const auto cloud = ToPcl(cloud_C, nullptr);
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
  ne.setMaxDepthChangeFactor(static_cast<float>(params.normal_depth_change_factor));
  ne.setNormalSmoothingSize(static_cast<float>(params.normal_smoothing_px));
  ne.setInputCloud(cloud);
  ne.compute(*normals);
  out.normals_ms = clock.ms();
  clock.Restart();

  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(static_cast<unsigned>(min_inliers));
  mps.setAngularThreshold(params.plane_angular_threshold_deg * M_PI / 180.0);
  mps.setDistanceThreshold(params.plane_distance_threshold_m);
  mps.setInputNormals(normals);
  mps.setInputCloud(cloud);
  std::vector<pcl::ModelCoefficients> coefficients;
  std::vector<pcl::PointIndices> inliers;
  mps.segment(coefficients, inliers);
  for (size_t k = 0; k < coefficients.size() && k < inliers.size(); ++k) {
    const auto& v = coefficients[k].values;
    if (v.size() < 4) continue;
    OrganizedPlane p;
    Eigen::Vector4d c(v[0], v[1], v[2], v[3]);
    const double len = c.head<3>().norm();
    if (!(len > 0)) continue;
    c /= len;
    if (c[3] < 0) c = -c;  // the camera (the origin) on the positive side
    p.coeff_C = c;
    p.inliers.assign(inliers[k].indices.begin(), inliers[k].indices.end());
    out.planes.push_back(std::move(p));
  }
  out.planes_ms = clock.ms();
  return out;
}

std::vector<std::vector<int>> EuclideanComponents(const OrganizedCloud& cloud_C,
                                                  const std::vector<uint8_t>& keep,
                                                  double distance_m, int min_points,
                                                  int max_points) {
  const auto cloud = ToPcl(cloud_C, &keep);
  // No label cloud: PCL 1.13's comparator compares only the labels in its "exclude" set (the
  // set works as an include list), so the plane and the points off the table are holes here.
  auto comparator = std::make_shared<pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>>();
  comparator->setInputCloud(cloud);
  comparator->setDistanceThreshold(static_cast<float>(distance_m), /*depth_dependent=*/true);
  pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZ, pcl::Label> seg(comparator);
  seg.setInputCloud(cloud);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> components;
  seg.segment(labels, components);
  std::vector<std::vector<int>> out;
  for (const auto& c : components) {
    const int n = static_cast<int>(c.indices.size());
    if (n < min_points || n > max_points) continue;
    out.emplace_back(c.indices.begin(), c.indices.end());
  }
  return out;
}

}  // namespace tandem::perception::internal

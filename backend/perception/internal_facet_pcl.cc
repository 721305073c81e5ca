// The PCL parts of facet detection: integral-image normals (the comparison method) and the
// RANSAC support plane. PCL headers are included here only.
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <limits>

#include "perception/internal_facet_steps.h"

namespace tandem::perception::internal {

void ComputePclNormals(int radius_px, double max_depth_diff_m, FacetScratch& s) {
  const Image<float>& p = s.points_C;
  const int w = p.width(), h = p.height();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(w, h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      pcl::PointXYZ& q = cloud->at(u, v);
      const float z = p.at(u, v, 2);
      q.x = z > 0 ? p.at(u, v, 0) : nan;
      q.y = z > 0 ? p.at(u, v, 1) : nan;
      q.z = z > 0 ? z : nan;
    }
  }
  cloud->is_dense = false;
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  // PCL marks a border where neighbouring depths differ by more than factor * 2 (z + 1).
  ne.setMaxDepthChangeFactor(static_cast<float>(max_depth_diff_m / 4.0));
  ne.setNormalSmoothingSize(static_cast<float>(2 * radius_px + 1));
  ne.setInputCloud(cloud);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  s.normals_C.ResizeNoFill(w, h, 3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const pcl::Normal& n = normals.at(u, v);
      float* out = &s.normals_C.at(u, v, 0);
      const float len =
          std::sqrt(n.normal_x * n.normal_x + n.normal_y * n.normal_y + n.normal_z * n.normal_z);
      if (!std::isfinite(len) || len < 0.5f || !(p.at(u, v, 2) > 0)) {
        out[0] = out[1] = out[2] = 0.0f;
        continue;
      }
      // Toward the camera, whatever PCL's viewpoint flip did.
      const float sign =
          n.normal_x * p.at(u, v, 0) + n.normal_y * p.at(u, v, 1) + n.normal_z * p.at(u, v, 2) > 0
              ? -1.0f
              : 1.0f;
      out[0] = sign * n.normal_x / len;
      out[1] = sign * n.normal_y / len;
      out[2] = sign * n.normal_z / len;
    }
  }
}

std::optional<SupportSurface> FitPlaneRansac(const Image<float>& p, const Eigen::Isometry3d& X_WC,
                                             double distance_m, int min_inliers) {
  const int w = p.width(), h = p.height();
  // About 6k samples are plenty for one dominant plane and keep RANSAC at a few ms.
  const int stride = std::max(1, static_cast<int>(std::sqrt(w * static_cast<double>(h) / 6000)));
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(static_cast<size_t>(w / stride + 1) * (h / stride + 1));
  for (int v = 0; v < h; v += stride) {
    for (int u = 0; u < w; u += stride) {
      if (p.at(u, v, 2) > 0)
        cloud->push_back(pcl::PointXYZ(p.at(u, v, 0), p.at(u, v, 1), p.at(u, v, 2)));
    }
  }
  if (cloud->size() < 3) return std::nullopt;
  // SACSegmentation(random = false) seeds its generator with a constant: same frame, same plane.
  pcl::SACSegmentation<pcl::PointXYZ> seg(false);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance_m);
  // 200 draws miss a plane holding half of the points with probability (7/8)^200 ~ 3e-12,
  // one holding a quarter with (63/64)^200 ~ 0.04.
  seg.setMaxIterations(200);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (coefficients.values.size() != 4 || inliers.indices.empty()) return std::nullopt;
  Eigen::Vector3d n_C(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double d_C = coefficients.values[3];
  const double len = n_C.norm();
  if (!(len > 0)) return std::nullopt;
  n_C /= len;
  d_C /= len;
  if (d_C < 0) {  // the camera (origin of C) on the positive side
    n_C = -n_C;
    d_C = -d_C;
  }
  int count = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float* q = &p.at(u, v, 0);
      if (q[2] > 0 &&
          std::fabs(n_C.x() * q[0] + n_C.y() * q[1] + n_C.z() * q[2] + d_C) <= distance_m)
        ++count;
    }
  }
  if (count < min_inliers) return std::nullopt;
  SupportSurface plane;
  plane.n_W = X_WC.linear() * n_C;
  plane.d = d_C - plane.n_W.dot(X_WC.translation());
  plane.source = "ransac";
  return plane;
}

}  // namespace tandem::perception::internal

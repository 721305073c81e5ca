#include "perception/points_target.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace tandem::perception {

std::optional<PointsTarget> TargetFromPoints(const std::vector<Eigen::Vector3d>& points_W,
                                             const SupportSurface& support, int min_points) {
  if (static_cast<int>(points_W.size()) < std::max(1, min_points)) return std::nullopt;
  const Eigen::Vector3d n = support.n_W.normalized();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double top = -1e9;
  for (const auto& p : points_W) {
    mean += p;
    top = std::max(top, support.Height(p));
  }
  mean /= static_cast<double>(points_W.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : points_W) {
    Eigen::Vector3d d = p - mean;
    d -= d.dot(n) * n;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  PointsTarget t;
  t.axis_W = eig.eigenvectors().col(2);
  const Eigen::Vector3d across = n.cross(t.axis_W).normalized();
  double lo = 1e9, hi = -1e9;
  for (const auto& p : points_W) {
    lo = std::min(lo, (p - mean).dot(across));
    hi = std::max(hi, (p - mean).dot(across));
  }
  t.target_W = mean + (top - support.Height(mean)) * n;
  t.top_height_m = top;
  t.width_m = std::clamp(hi - lo, 0.0, 0.3);
  return t;
}

}  // namespace tandem::perception

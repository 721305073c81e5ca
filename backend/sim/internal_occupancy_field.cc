#include "sim/internal_occupancy_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/distance_transform.h"

namespace tandem::sim::internal {
namespace {

constexpr double kFar = 1e20;  // "no voxel": large and finite, as the transform needs

}  // namespace

OccupancyField::OccupancyField(const std::vector<Eigen::Vector3d>& centers_W, double voxel_m,
                               double reach_m)
    : voxel_m_(voxel_m) {
  if (centers_W.empty()) return;
  Eigen::Vector3d lo = centers_W.front(), hi = centers_W.front();
  for (const auto& c : centers_W) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double pad = reach_m + voxel_m;
  origin_W_ = lo - Eigen::Vector3d::Constant(pad);
  n_ = (((hi - lo).array() + 2 * pad) / voxel_m).ceil().cast<int>() + 1;
  const size_t total = static_cast<size_t>(n_.x()) * n_.y() * n_.z();
  std::vector<double> f(total, kFar);
  auto at = [&](int x, int y, int z) { return (static_cast<size_t>(z) * n_.y() + y) * n_.x() + x; };
  for (const auto& c : centers_W) {
    const Eigen::Vector3i i = ((c - origin_W_) / voxel_m).array().round().cast<int>();
    if ((i.array() >= 0).all() && (i.array() < n_.array()).all()) f[at(i.x(), i.y(), i.z())] = 0;
  }
  // Separable: along x, then y, then z (squared distances in cells).
  const int longest = n_.maxCoeff();
  std::vector<double> line(longest), out(longest), zbuf(longest + 1);
  std::vector<int> vbuf(longest);
  for (int z = 0; z < n_.z(); ++z)
    for (int y = 0; y < n_.y(); ++y) {
      double* row = &f[at(0, y, z)];
      SquaredDistance1d(row, n_.x(), 1, out.data(), 1, vbuf.data(), zbuf.data());
      std::copy(out.begin(), out.begin() + n_.x(), row);
    }
  for (int z = 0; z < n_.z(); ++z)
    for (int x = 0; x < n_.x(); ++x) {
      for (int y = 0; y < n_.y(); ++y) line[y] = f[at(x, y, z)];
      SquaredDistance1d(line.data(), n_.y(), 1, out.data(), 1, vbuf.data(), zbuf.data());
      for (int y = 0; y < n_.y(); ++y) f[at(x, y, z)] = out[y];
    }
  for (int y = 0; y < n_.y(); ++y)
    for (int x = 0; x < n_.x(); ++x) {
      for (int z = 0; z < n_.z(); ++z) line[z] = f[at(x, y, z)];
      SquaredDistance1d(line.data(), n_.z(), 1, out.data(), 1, vbuf.data(), zbuf.data());
      for (int z = 0; z < n_.z(); ++z) f[at(x, y, z)] = out[z];
    }
  dist_m_.resize(total);
  for (size_t i = 0; i < total; ++i) {
    dist_m_[i] = f[i] >= 0.5 * kFar ? std::numeric_limits<float>::infinity()
                                    : static_cast<float>(std::sqrt(f[i]) * voxel_m);
  }
}

bool OccupancyField::Hits(const Eigen::Vector3d& c_W, double radius_m) const {
  if (empty()) return false;
  const Eigen::Vector3i i = ((c_W - origin_W_) / voxel_m_).array().round().cast<int>();
  if ((i.array() < 0).any() || (i.array() >= n_.array()).any()) return false;  // beyond reach
  const float d = dist_m_[(static_cast<size_t>(i.z()) * n_.y() + i.y()) * n_.x() + i.x()];
  return d - voxel_m_ < radius_m;
}

}  // namespace tandem::sim::internal

#include "perception/color_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/check.h"
#include "perception/internal_lanes.h"

namespace tandem::perception {

void GmmAccumulator::Clear(int components) {
  TANDEM_DEMAND(components >= 1 && components <= 255);
  sums_.assign(static_cast<size_t>(components) * kSums, 0.0);
}

Eigen::Vector3d GmmAccumulator::Mean(int k) const {
  const double* s = &sums_[static_cast<size_t>(k) * kSums];
  return Eigen::Vector3d(s[1], s[2], s[3]) / s[0];
}

Eigen::Matrix3d GmmAccumulator::Covariance(int k) const {
  const double* s = &sums_[static_cast<size_t>(k) * kSums];
  Eigen::Matrix3d outer;
  outer << s[4], s[5], s[6], s[5], s[7], s[8], s[6], s[8], s[9];
  const Eigen::Vector3d mu = Mean(k);
  return outer / s[0] - mu * mu.transpose();
}

ColorGmm ColorGmm::Fit(const GmmAccumulator& stats, double variance_floor) {
  TANDEM_DEMAND(variance_floor > 0.0);
  double total = 0.0;
  for (int k = 0; k < stats.components(); ++k) total += stats.weight(k);
  ColorGmm gmm;
  if (total <= 0.0) return gmm;
  const double log_2pi = std::log(2.0 * M_PI);
  for (int k = 0; k < stats.components(); ++k) {
    if (stats.weight(k) <= 0.0) continue;
    const Eigen::Vector3d mu = stats.Mean(k);
    const Eigen::Matrix3d sigma =
        stats.Covariance(k) + variance_floor * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d h = 0.5 * sigma.inverse();
    Component c;
    c.weight = stats.weight(k) / total;
    for (int i = 0; i < 3; ++i) c.mu[i] = static_cast<float>(mu[i]);
    const double a[6] = {h(0, 0), 2 * h(0, 1), 2 * h(0, 2), h(1, 1), 2 * h(1, 2), h(2, 2)};
    for (int i = 0; i < 6; ++i) c.a[i] = static_cast<float>(a[i]);
    c.c0 = static_cast<float>(-std::log(c.weight) + 0.5 * std::log(sigma.determinant()) +
                              1.5 * log_2pi);
    gmm.comps_.push_back(c);
  }
  return gmm;
}

Eigen::Vector3d ColorGmm::mean(int k) const {
  return {comps_[k].mu[0], comps_[k].mu[1], comps_[k].mu[2]};
}

void ColorGmm::CostBatch(const float* rgb, int n, float* cost, uint8_t* best_k) const {
  using internal::kLanes;
  using internal::LaneMask;
  using internal::Lanes;
  TANDEM_DEMAND(n >= 0 && n <= kBatch);
  static_assert(kBatch % kLanes == 0);
  // Planar copies, then per component (its constants broadcast once) the same arithmetic as
  // Cost() on four pixels at a time.
  const int blocks = (n + kLanes - 1) / kLanes;
  alignas(16) float r[kBatch], g[kBatch], b[kBatch];
  for (int i = 0; i < n; ++i) {
    r[i] = rgb[3 * i];
    g[i] = rgb[3 * i + 1];
    b[i] = rgb[3 * i + 2];
  }
  for (int i = n; i < blocks * kLanes; ++i) r[i] = g[i] = b[i] = 0.0f;
  // As Cost(): start above any finite cost, so a NaN or infinite term never wins.
  Lanes best[kBatch / kLanes];
  LaneMask arg[kBatch / kLanes];
  for (int j = 0; j < blocks; ++j) {
    best[j] = Lanes{} + 3.4e38f;
    arg[j] = LaneMask{};
  }
  for (size_t k = 0; k < comps_.size(); ++k) {
    const Component& c = comps_[k];
    const Lanes mr = Lanes{} + c.mu[0], mg = Lanes{} + c.mu[1], mb = Lanes{} + c.mu[2];
    const Lanes a0 = Lanes{} + c.a[0], a1 = Lanes{} + c.a[1], a2 = Lanes{} + c.a[2];
    const Lanes a3 = Lanes{} + c.a[3], a4 = Lanes{} + c.a[4], a5 = Lanes{} + c.a[5];
    const Lanes c0 = Lanes{} + c.c0;
    const LaneMask kk = LaneMask{} + static_cast<int32_t>(k);
    for (int j = 0; j < blocks; ++j) {
      Lanes dr, dg, db;
      std::memcpy(&dr, r + kLanes * j, sizeof dr);
      std::memcpy(&dg, g + kLanes * j, sizeof dg);
      std::memcpy(&db, b + kLanes * j, sizeof db);
      dr -= mr;
      dg -= mg;
      db -= mb;
      const Lanes e =
          c0 + dr * (a0 * dr + a1 * dg + a2 * db) + dg * (a3 * dg + a4 * db) + a5 * db * db;
      const LaneMask lower = e < best[j];
      best[j] = internal::Select(lower, e, best[j]);
      arg[j] = (kk & lower) | (arg[j] & ~lower);
    }
  }
  std::memcpy(cost, best, sizeof(float) * n);
  if (best_k) {
    for (int i = 0; i < n; ++i) best_k[i] = static_cast<uint8_t>(arg[i / kLanes][i % kLanes]);
  }
}

float ColorGmm::MixtureCost(const float* rgb, uint8_t* best_k) const {
  const float best = Cost(rgb, best_k);
  double sum = 0.0;
  for (const Component& c : comps_) {
    const float dr = rgb[0] - c.mu[0], dg = rgb[1] - c.mu[1], db = rgb[2] - c.mu[2];
    const float e = c.c0 + dr * (c.a[0] * dr + c.a[1] * dg + c.a[2] * db) +
                    dg * (c.a[3] * dg + c.a[4] * db) + c.a[5] * db * db;
    sum += std::exp(static_cast<double>(best - e));
  }
  return best - static_cast<float>(std::log(sum));
}

namespace {

// The cluster with the largest principal variance, its mean and principal axis; -1 if no
// cluster can be split.
int WidestCluster(const GmmAccumulator& acc, Eigen::Vector3d* mean, Eigen::Vector3d* axis) {
  int widest = -1;
  double widest_var = 0.0;
  for (int k = 0; k < acc.components(); ++k) {
    if (acc.weight(k) <= 0.0) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(acc.Covariance(k));
    if (eig.eigenvalues()[2] > widest_var) {
      widest_var = eig.eigenvalues()[2];
      widest = k;
      *mean = acc.Mean(k);
      *axis = eig.eigenvectors().col(2);
    }
  }
  return widest;
}

}  // namespace

void InitialComponents(const float* rgb, const float* weights, size_t n, int components,
                       uint8_t* assignment) {
  for (size_t i = 0; i < n; ++i) assignment[i] = 0;
  GmmAccumulator acc(components);
  for (int next = 1; next < components; ++next) {
    acc.Clear(components);
    for (size_t i = 0; i < n; ++i) {
      acc.Add(assignment[i], rgb + 3 * i, weights ? weights[i] : 1.0f);
    }
    Eigen::Vector3d mean, axis;
    const int widest = WidestCluster(acc, &mean, &axis);
    if (widest < 0) return;
    const double split = axis.dot(mean);
    for (size_t i = 0; i < n; ++i) {
      const float* c = rgb + 3 * i;
      if (assignment[i] == widest && axis[0] * c[0] + axis[1] * c[1] + axis[2] * c[2] > split) {
        assignment[i] = static_cast<uint8_t>(next);
      }
    }
  }
}

}  // namespace tandem::perception

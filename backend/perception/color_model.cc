#include "perception/color_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "common/check.h"

namespace tandem::perception {

void GmmAccumulator::Clear(int components) {
  TANDEM_DEMAND(components >= 1 && components <= 255);
  weight_.assign(components, 0.0);
  sum_.assign(components, Eigen::Vector3d::Zero());
  outer_.assign(components, Eigen::Matrix3d::Zero());
}

void GmmAccumulator::Add(int k, const float* rgb, float weight) {
  const Eigen::Vector3d c(rgb[0], rgb[1], rgb[2]);
  weight_[k] += weight;
  sum_[k] += weight * c;
  outer_[k] += weight * c * c.transpose();
}

Eigen::Vector3d GmmAccumulator::Mean(int k) const { return sum_[k] / weight_[k]; }

Eigen::Matrix3d GmmAccumulator::Covariance(int k) const {
  const Eigen::Vector3d mu = Mean(k);
  return outer_[k] / weight_[k] - mu * mu.transpose();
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

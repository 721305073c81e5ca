#pragma once
/**
 * @file Gaussian mixture color models with per-pixel component assignment (paper 000,
 * eq. (2); Rother et al., GrabCut, SIGGRAPH 2004).
 */

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tandem::perception {

/** Weighted sufficient statistics (count, sum, sum of outer products) per GMM component. */
class GmmAccumulator {
 public:
  explicit GmmAccumulator(int components = 5) { Clear(components); }
  /** Forgets all samples; `components` >= 1. */
  void Clear(int components);
  /** Adds color `rgb` (3 values, 8-bit units) with `weight` > 0 to component k. Inline: it
   * runs once per graph pixel and GrabCut iteration. */
  void Add(int k, const float* rgb, float weight = 1.0f) {
    double* s = &sums_[static_cast<size_t>(k) * kSums];
    const double w = weight, r = rgb[0], g = rgb[1], b = rgb[2];
    const double wr = w * r, wg = w * g, wb = w * b;
    s[0] += w;
    s[1] += wr;
    s[2] += wg;
    s[3] += wb;
    s[4] += wr * r;
    s[5] += wr * g;
    s[6] += wr * b;
    s[7] += wg * g;
    s[8] += wg * b;
    s[9] += wb * b;
  }
  int components() const { return static_cast<int>(sums_.size() / kSums); }
  double weight(int k) const { return sums_[static_cast<size_t>(k) * kSums]; }
  /** Mean of component k (undefined if its weight is 0). */
  Eigen::Vector3d Mean(int k) const;
  /** Maximum-likelihood covariance of component k. */
  Eigen::Matrix3d Covariance(int k) const;

 private:
  // Per component: weight, the weighted sums of r, g, b, and of rr rg rb gg gb bb.
  static constexpr size_t kSums = 10;
  std::vector<double> sums_;
};

/**
 * A K-component Gaussian mixture over RGB in 8-bit units. Cost() is eq. (2) minimised over
 * the component, -log pi_k - log N(c | mu_k, Sigma_k), with the arg-min being the pixel's
 * component assignment k_i. Immutable once fitted; cheap to copy.
 */
class ColorGmm {
 public:
  ColorGmm() = default;
  /**
   * Fits weights, means and covariances to `stats`; `variance_floor` (> 0, (8-bit units)^2)
   * is added to each covariance's diagonal; at >= 1 that keeps Cost() >= 1.5 log(2 pi) > 0.
   * Components without weight are dropped.
   */
  static ColorGmm Fit(const GmmAccumulator& stats, double variance_floor);

  /** True when no component has weight (nothing to compare against). */
  bool empty() const { return comps_.empty(); }
  int components() const { return static_cast<int>(comps_.size()); }
  /** Mixing weight pi_k of stored component k (components are renumbered 0..components()-1). */
  double weight(int k) const { return comps_[k].weight; }
  Eigen::Vector3d mean(int k) const;

  /** Eq. (2): min_k of -log pi_k - log N(rgb | k); `best_k` (may be null) gets the arg-min.
   * Precondition: !empty(). */
  float Cost(const float* rgb, uint8_t* best_k) const {
    float best = 3.4e38f;
    uint8_t arg = 0;
    for (size_t k = 0; k < comps_.size(); ++k) {
      const Component& c = comps_[k];
      const float dr = rgb[0] - c.mu[0], dg = rgb[1] - c.mu[1], db = rgb[2] - c.mu[2];
      const float e = c.c0 + dr * (c.a[0] * dr + c.a[1] * dg + c.a[2] * db) +
                      dg * (c.a[3] * dg + c.a[4] * db) + c.a[5] * db * db;
      if (e < best) {
        best = e;
        arg = static_cast<uint8_t>(k);
      }
    }
    if (best_k) *best_k = arg;
    return best;
  }
  /** Cost() of `n` <= kBatch interleaved colors at once (vectorised across pixels); writes
   * cost[i] and, if `best_k` is not null, best_k[i]. Precondition: !empty(). */
  static constexpr int kBatch = 64;
  void CostBatch(const float* rgb, int n, float* cost, uint8_t* best_k) const;
  /** -log sum_k pi_k N(rgb | k), the whole mixture (what cv::grabCut uses); `best_k` as Cost().
   * Precondition: !empty(). */
  float MixtureCost(const float* rgb, uint8_t* best_k) const;

 private:
  struct Component {
    double weight = 0.0;
    float mu[3] = {};
    // 0.5 * inverse covariance as a quadratic form: a0 r^2 + a1 rg + a2 rb + a3 g^2 + a4 gb
    // + a5 b^2 (off-diagonal terms doubled).
    float a[6] = {};
    // -log pi + 0.5 log det Sigma + 1.5 log(2 pi)
    float c0 = 0.0f;
  };
  std::vector<Component> comps_;
};

/**
 * Initial component of each of `n` colors (3 floats each, weights may be null = 1) by
 * Orchard-Bouman splitting: K-1 times, split the cluster with the largest covariance
 * eigenvalue through its mean, across that eigenvector. Deterministic. Writes `components`.
 */
void InitialComponents(const float* rgb, const float* weights, size_t n, int components,
                       uint8_t* assignment);

}  // namespace tandem::perception

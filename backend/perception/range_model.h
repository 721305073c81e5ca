#pragma once
/** @file Depth histograms for the range regional term (paper 000, eq. (3)). */

#include <vector>

namespace tandem::perception {

/**
 * A histogram of depths over [min_m, max_m] with bins of `bin_m` meters (widened if that
 * would exceed 4096 bins) and a Laplace prior of `prior_count` per bin, so that every depth
 * has a finite cost. Fill with Add(), then Finalize() before Cost().
 */
class RangeHistogram {
 public:
  RangeHistogram() = default;
  /** Throws std::invalid_argument if max_m < min_m, bin_m <= 0 or prior_count <= 0. */
  RangeHistogram(double min_m, double max_m, double bin_m, double prior_count);

  /** Forgets all samples. */
  void Clear();
  /** Adds a depth (meters, > 0; values outside the range go to the end bins) with `weight`. */
  void Add(float depth_m, float weight = 1.0f);
  /** Turns counts into costs; call after the last Add(). */
  void Finalize();
  /** Eq. (3): -log hist(depth_m), the normalised (smoothed) bin frequency. */
  float Cost(float depth_m) const { return cost_[Bin(depth_m)]; }
  /** Normalised frequency of depth_m's bin (in (0, 1]). */
  double Probability(float depth_m) const;
  int bins() const { return static_cast<int>(count_.size()); }
  double bin_m() const { return bin_m_; }

 private:
  int Bin(float depth_m) const {
    const int b = static_cast<int>((depth_m - min_m_) * inv_bin_);
    return b < 0 ? 0 : (b >= static_cast<int>(count_.size()) ? bins() - 1 : b);
  }
  double min_m_ = 0.0, bin_m_ = 1.0, prior_ = 1.0;
  float inv_bin_ = 1.0f;
  std::vector<double> count_;
  std::vector<float> cost_;
};

}  // namespace tandem::perception

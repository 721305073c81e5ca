#include "perception/range_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tandem::perception {

RangeHistogram::RangeHistogram(double min_m, double max_m, double bin_m, double prior_count) {
  if (!(max_m >= min_m) || !(bin_m > 0.0) || !(prior_count > 0.0)) {
    std::ostringstream os;
    os << "RangeHistogram: need max_m >= min_m, bin_m > 0, prior_count > 0; got min_m=" << min_m
       << " max_m=" << max_m << " bin_m=" << bin_m << " prior_count=" << prior_count;
    throw std::invalid_argument(os.str());
  }
  constexpr int kMaxBins = 4096;
  int bins = static_cast<int>(std::floor((max_m - min_m) / bin_m)) + 1;
  if (bins > kMaxBins) {
    bin_m = (max_m - min_m) / (kMaxBins - 1);
    bins = kMaxBins;
  }
  min_m_ = min_m;
  bin_m_ = bin_m;
  prior_ = prior_count;
  inv_bin_ = static_cast<float>(1.0 / bin_m);
  count_.assign(bins, 0.0);
  cost_.assign(bins, 0.0f);
}

void RangeHistogram::Clear() { count_.assign(count_.size(), 0.0); }

void RangeHistogram::Add(float depth_m, float weight) { count_[Bin(depth_m)] += weight; }

void RangeHistogram::Finalize() {
  double total = 0.0;
  for (double c : count_) total += c + prior_;
  for (size_t b = 0; b < count_.size(); ++b) {
    cost_[b] = static_cast<float>(-std::log((count_[b] + prior_) / total));
  }
}

double RangeHistogram::Probability(float depth_m) const {
  return std::exp(-static_cast<double>(Cost(depth_m)));
}

}  // namespace tandem::perception

#include "planning/path_check.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::planning {

std::optional<PathViolation> DenselyCheck(const std::vector<std::vector<double>>& path,
                                          const ValidityFn& validity, double max_step) {
  if (!(max_step > 0)) {
    throw std::invalid_argument("DenselyCheck: max_step = " + std::to_string(max_step) +
                                " must be > 0");
  }
  if (path.empty()) return std::nullopt;
  if (!validity(path.front())) return PathViolation{0, 0.0, path.front()};
  std::vector<double> q;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const auto& a = path[i];
    const auto& b = path[i + 1];
    double d2 = 0;
    for (size_t j = 0; j < a.size(); ++j) d2 += (b[j] - a[j]) * (b[j] - a[j]);
    const int steps = std::max(1, static_cast<int>(std::ceil(std::sqrt(d2) / max_step)));
    for (int k = 1; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      q.resize(a.size());
      for (size_t j = 0; j < a.size(); ++j) q[j] = a[j] + f * (b[j] - a[j]);
      if (!validity(q)) return PathViolation{static_cast<int>(i), f, q};
    }
  }
  return std::nullopt;
}

}  // namespace tandem::planning

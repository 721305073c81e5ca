#pragma once
/**
 * @file Felzenszwalb and Huttenlocher's squared Euclidean distance transform of a sampled
 * function in 1-D ("Distance Transforms of Sampled Functions", 2012): d[q] = min_p (q - p)^2 +
 * f[p], the lower envelope of the parabolas rooted at every sample. Applied along each axis in
 * turn it gives the exact N-D transform (the simulated operator's 2-D error distances, the
 * collision checker's 3-D occupancy field). Header-only: the simulated operator needs exact
 * integers (int64_t), the occupancy field doubles.
 */

#include <cstddef>
#include <limits>

namespace tandem {

/**
 * d[q * stride_d] = min_p (q - p)^2 + f[p * stride_f] for q in [0, n), n >= 1. `v` (n ints)
 * and `z` (n + 1 doubles) are the caller's scratch. "No sample" is a large finite f (an
 * infinity would make the envelope's breakpoints NaN). Integer T gives exact integer results;
 * the breakpoints are doubles.
 */
template <typename T>
void SquaredDistance1d(const T* f, int n, std::ptrdiff_t stride_f, T* d, std::ptrdiff_t stride_d,
                       int* v, double* z) {
  auto meet = [&](int q, int p) {
    return (static_cast<double>(f[q * stride_f] + static_cast<T>(q) * q) -
            static_cast<double>(f[p * stride_f] + static_cast<T>(p) * p)) /
           (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const T dq = static_cast<T>(q - v[k]);
    d[q * stride_d] = dq * dq + f[v[k] * stride_f];
  }
}

}  // namespace tandem

#pragma once
/**
 * @file Four-lane float vectors (the compiler's portable vector extension: one SSE or NEON
 * register) for the segmenter's per-pixel loops, and an exp() over them.
 */

#include <bit>
#include <cstddef>
#include <cstdint>

namespace tandem::perception::internal {

using Lanes = float __attribute__((vector_size(16)));
using LaneMask = int32_t __attribute__((vector_size(16)));
using LaneInts = int32_t __attribute__((vector_size(16)));
constexpr int kLanes = 4;

/** Per lane: mask ? a : b, `mask` lanes all ones or all zeros (a comparison's result). */
inline Lanes Select(LaneMask mask, Lanes a, Lanes b) {
  return std::bit_cast<Lanes>((std::bit_cast<LaneMask>(a) & mask) |
                              (std::bit_cast<LaneMask>(b) & ~mask));
}

/**
 * exp(x) per lane for x <= 0 (0 below -87): x = n ln 2 + r with |r| <= ln 2 / 2, e^r by its
 * degree-6 Taylor polynomial (relative error < 3e-7, about two float ulps), 2^n put into the
 * exponent bits.
 */
inline Lanes ExpNonPositive(Lanes x) {
  const Lanes zero = {};
  const LaneMask underflow = x < -87.0f;
  x = Select(underflow, zero, x);
  // Round x / ln 2 to the nearest integer by the 1.5 * 2^23 trick (|x / ln 2| < 2^22).
  const Lanes shifted = x * 1.44269504f + 12582912.0f;
  const Lanes n = shifted - 12582912.0f;
  const Lanes r = (x - n * 0.693359375f) - n * -2.12194440e-4f;
  Lanes p = Lanes{} + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const LaneInts exponent = (__builtin_convertvector(n, LaneInts) + 127) << 23;
  return Select(underflow, zero, p * std::bit_cast<Lanes>(exponent));
}

/** v[i] = exp(-scale * v[i]) for v[i] * scale >= 0, in place. */
inline void ExpNegativeScaled(float scale, float* v, size_t n) {
  size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    Lanes x;
    __builtin_memcpy(&x, v + i, sizeof x);
    x = ExpNonPositive(x * -scale);
    __builtin_memcpy(v + i, &x, sizeof x);
  }
  for (; i < n; ++i) {
    Lanes x = {-scale * v[i], 0.0f, 0.0f, 0.0f};
    v[i] = ExpNonPositive(x)[0];
  }
}

}  // namespace tandem::perception::internal

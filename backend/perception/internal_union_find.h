#pragma once
/** @file Union-find over pixel indices (path halving; the smaller index is the root). */

#include <cstdint>
#include <vector>

namespace tandem::perception::internal {

/** The root of i's set (path halving as it goes). */
inline int32_t FindRoot(std::vector<int32_t>& parent, int32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/** Joins a's and b's sets; the smaller root stays the root. */
inline void JoinSets(std::vector<int32_t>& parent, int32_t a, int32_t b) {
  a = FindRoot(parent, a);
  b = FindRoot(parent, b);
  if (a < b) {
    parent[b] = a;
  } else if (b < a) {
    parent[a] = b;
  }
}

}  // namespace tandem::perception::internal

#include "common/check.h"

namespace tandem::internal {

void ThrowInvariant(const char* condition, const char* file, int line, const std::string& detail) {
  std::ostringstream os;
  os << "invariant failed: " << condition << " at " << file << ":" << line;
  if (!detail.empty()) os << " (" << detail << ")";
  throw InvariantError(os.str());
}

}  // namespace tandem::internal

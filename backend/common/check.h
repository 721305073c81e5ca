#pragma once
/** @file Always-on invariant checks (house style: no bare assert). */

#include <sstream>
#include <stdexcept>
#include <string>

namespace tandem {

/** Thrown when an internal invariant is violated: a bug in Tandem, never bad input. */
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] void ThrowInvariant(const char* condition, const char* file, int line,
                                 const std::string& detail);
}  // namespace internal

}  // namespace tandem

/** Checks `cond` in every build type; throws tandem::InvariantError naming it if false. */
#define TANDEM_DEMAND(cond)                                                         \
  do {                                                                              \
    if (!(cond)) ::tandem::internal::ThrowInvariant(#cond, __FILE__, __LINE__, {}); \
  } while (false)

/** As TANDEM_DEMAND, with a streamed detail message: TANDEM_DEMAND_MSG(n > 0, "n=" << n). */
#define TANDEM_DEMAND_MSG(cond, msg)                                                         \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::ostringstream tandem_demand_os;                                                   \
      tandem_demand_os << msg; /* NOLINT(bugprone-macro-parentheses): a << chain */          \
      ::tandem::internal::ThrowInvariant(#cond, __FILE__, __LINE__, tandem_demand_os.str()); \
    }                                                                                        \
  } while (false)

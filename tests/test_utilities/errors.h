#pragma once
// The message of the exception a call throws, for tests that check what an error names.
#include <exception>
#include <string>

namespace tandem::testing {

/** What `f()` throws (std::exception::what), or "(no error)" when it returns. */
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace tandem::testing

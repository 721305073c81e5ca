#pragma once
/** @file Wall-clock intervals on the steady clock, for timings that are reported (never decided
 * on). */

#include <chrono>

namespace tandem {

using SteadyClock = std::chrono::steady_clock;

/** Seconds from t0 to now. */
inline double SecondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

/** Milliseconds from t0 to now. */
inline double MsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
}

/** Started when made; reads the time since then (or since Restart). */
class Stopwatch {
 public:
  Stopwatch() : t0_(SteadyClock::now()) {}
  void Restart() { t0_ = SteadyClock::now(); }
  double seconds() const { return SecondsSince(t0_); }
  double ms() const { return MsSince(t0_); }
  SteadyClock::time_point start() const { return t0_; }

 private:
  SteadyClock::time_point t0_;
};

}  // namespace tandem

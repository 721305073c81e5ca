#pragma once
/** @file Cooperative cancellation for long operations (OMPL's PlannerTerminationCondition idea). */

#include <atomic>
#include <memory>

namespace tandem {

/**
 * A cheap, copyable handle on a shared "cancelled" flag. The owner of a request calls
 * Cancel(); the long operation polls cancelled() in its loops and returns a Cancelled status.
 * Thread-safe. A default-constructed token can never be cancelled.
 * shared_ptr: the flag is shared by the requester and the worker, whichever lives longer.
 */
class CancelToken {
 public:
  CancelToken() = default;
  /** A token that can be cancelled. */
  static CancelToken Make() {
    CancelToken t;
    t.flag_ = std::make_shared<std::atomic<bool>>(false);
    return t;
  }
  void Cancel() const {
    if (flag_) flag_->store(true, std::memory_order_relaxed);
  }
  bool cancelled() const { return flag_ && flag_->load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

}  // namespace tandem

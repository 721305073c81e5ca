#pragma once
/**
 * @file A small pool of threads that runs selection work off the HTTP threads. The
 * SelectionService keeps three: one for the answers' segmentations, and at a lower priority
 * one for polishes and one for model fits, so that background work never delays the next
 * stroke's mask.
 */

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tandem::app {

/**
 * Runs posted tasks on `threads` worker threads in FIFO order. Tasks must not throw (wrap
 * them; SelectionService hands results back through promises). The destructor runs the tasks
 * still queued, then joins. Thread-safe.
 */
class SelectionWorker {
 public:
  /**
   * `threads` >= 1; `nice` in [0, 19] lowers the threads' priority (background work that
   * must yield to the answers and the browser); throws std::invalid_argument otherwise.
   */
  explicit SelectionWorker(int threads, int nice = 0);
  ~SelectionWorker();
  SelectionWorker(const SelectionWorker&) = delete;
  SelectionWorker& operator=(const SelectionWorker&) = delete;

  void Post(std::function<void()> task);

 private:
  void Loop();

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;  // guarded by mu_
  bool stopping_ = false;                    // guarded by mu_
  std::vector<std::thread> threads_;
};

}  // namespace tandem::app

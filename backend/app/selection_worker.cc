#include "app/selection_worker.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace tandem::app {

SelectionWorker::SelectionWorker(int threads, int nice) {
  if (threads < 1) {
    throw std::invalid_argument("worker_threads: " + std::to_string(threads) + " must be >= 1");
  }
  if (nice < 0 || nice > 19) {
    throw std::invalid_argument("nice: " + std::to_string(nice) + " must be in [0, 19]");
  }
  for (int i = 0; i < threads; ++i) {
    threads_.emplace_back([this, nice] {
      // Linux schedules threads as tasks: this thread alone yields to normal-priority work.
      // A refusal (a sandbox) only leaves it at normal priority.
      if (nice > 0) {
        (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice);
      }
      Loop();
    });
  }
}

SelectionWorker::~SelectionWorker() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void SelectionWorker::Post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(task));
  }
  cv_.notify_one();
}

void SelectionWorker::Loop() {
  while (true) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and nothing left to run
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    task();
  }
}

}  // namespace tandem::app

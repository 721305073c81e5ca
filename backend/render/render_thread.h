#pragma once
/** @file A dedicated thread that owns one Renderer and runs render jobs in order. */

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>

#include "render/renderer.h"

namespace tandem::render {

/**
 * Owns a Renderer on its own thread, because an EGL context is bound to the thread that made
 * it. Any thread may Submit() jobs; they run one at a time, in submission order, and their
 * results (or exceptions) come back through std::future.
 *
 * The constructor waits until the thread has created the Renderer and rethrows its error
 * (no EGL display, no GL 3.3 core, ...). The destructor runs every job already submitted,
 * then joins the thread. Submit() is thread-safe; it must not be called once destruction
 * has begun.
 */
class RenderThread {
 public:
  explicit RenderThread(const RendererParams& params = {});
  ~RenderThread();
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  /**
   * Queues `job(Renderer&)` and returns the future of its result. Exceptions thrown by the
   * job are stored in the future. A job must not wait on the future of a later job (the
   * thread runs one job at a time).
   */
  template <class F>
  auto Submit(F&& job) -> std::future<std::invoke_result_t<std::decay_t<F>&, Renderer&>> {
    using Result = std::invoke_result_t<std::decay_t<F>&, Renderer&>;
    // packaged_task is move-only; std::function needs a copyable callable, hence shared_ptr.
    auto task = std::make_shared<std::packaged_task<Result(Renderer&)>>(std::forward<F>(job));
    std::future<Result> result = task->get_future();
    Enqueue([task](Renderer& renderer) { (*task)(renderer); });
    return result;
  }

  /** The renderer's device_description(), read once at start. */
  const std::string& device_description() const { return device_description_; }

 private:
  void Enqueue(std::function<void(Renderer&)> job);
  void Run(const RendererParams& params, std::promise<std::string>& started);

  std::mutex mu_;
  std::condition_variable wake_;
  std::deque<std::function<void(Renderer&)>> jobs_;  // guarded by mu_
  bool stopping_ = false;                            // guarded by mu_
  std::string device_description_;
  std::thread thread_;
};

}  // namespace tandem::render

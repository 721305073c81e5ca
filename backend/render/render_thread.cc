#include "render/render_thread.h"

#include "common/check.h"

namespace tandem::render {

RenderThread::RenderThread(const RendererParams& params) {
  std::promise<std::string> started;
  std::future<std::string> started_future = started.get_future();
  // The thread owns the promise, so that set_value() never races with this frame's end.
  thread_ =
      std::thread([this, params, promise = std::move(started)]() mutable { Run(params, promise); });
  try {
    device_description_ = started_future.get();
  } catch (...) {
    thread_.join();  // Run() returns right after a failed start
    throw;
  }
}

RenderThread::~RenderThread() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void RenderThread::Enqueue(std::function<void(Renderer&)> job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    TANDEM_DEMAND_MSG(!stopping_, "RenderThread::Submit after destruction began");
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void RenderThread::Run(const RendererParams& params, std::promise<std::string>& started) {
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = Renderer::Create(params);
    started.set_value(renderer->device_description());
  } catch (...) {
    started.set_exception(std::current_exception());
    return;
  }
  while (true) {
    std::function<void(Renderer&)> job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) {
        break;  // stopping, and every submitted job has run
      }
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job(*renderer);  // a packaged_task: exceptions go to its future
  }
  // The renderer (and its EGL context) is destroyed here, on the thread that made it.
}

}  // namespace tandem::render

#include "render/render_thread.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

namespace tandem::render {
namespace {

RenderRequest SmallRequest() {
  RenderRequest r;
  r.camera.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, 1.0);
  r.want_color = false;
  r.want_labels = false;
  return r;
}

TEST(RenderThreadTest, RunsJobsFromTwoThreadsInOrderAndPropagatesErrors) {
  RenderThread thread;
  EXPECT_FALSE(thread.device_description().empty());
  const auto box = std::make_shared<const scene::TriMesh>(scene::MakeBox({1, 1, 1}));
  std::vector<int> order;  // touched only by jobs, i.e. on the render thread
  std::vector<std::future<float>> results[2];
  auto submit_all = [&](int who) {
    for (int i = 0; i < 10; ++i) {
      const double z = 2.0 + 0.1 * i + who;
      results[who].push_back(thread.Submit([&order, box, z, who, i](Renderer& r) {
        order.push_back(who * 100 + i);
        DrawItem item;
        item.mesh = box;
        item.X_WM = Eigen::Translation3d(0, 0, z + 0.5);
        RenderOutput out;
        r.Render({item}, SmallRequest(), out);
        return out.depth_m.at(32, 24);
      }));
    }
  };
  std::thread a(submit_all, 0), b(submit_all, 1);
  a.join();
  b.join();
  for (int who = 0; who < 2; ++who) {
    for (int i = 0; i < 10; ++i) {
      EXPECT_NEAR(results[who][i].get(), 2.0 + 0.1 * i + who, 1e-4);
    }
  }
  // Each submitter's jobs ran in its submission order.
  auto done = thread.Submit([&order](Renderer&) { return order; }).get();
  ASSERT_EQ(done.size(), 20u);
  int last[2] = {-1, -1};
  for (int id : done) {
    EXPECT_GT(id % 100, last[id / 100]);
    last[id / 100] = id % 100;
  }

  std::future<void> failing =
      thread.Submit([](Renderer&) { throw std::runtime_error("job failed on purpose"); });
  EXPECT_THROW(failing.get(), std::runtime_error);
  // The thread survives a failed job.
  EXPECT_EQ(thread.Submit([](Renderer&) { return 42; }).get(), 42);
}

TEST(RenderThreadTest, DestructorDrainsSubmittedJobs) {
  std::future<int> last;
  int ran = 0;
  {
    RenderThread thread;
    for (int i = 0; i < 5; ++i) {
      last = thread.Submit([&ran](Renderer&) { return ++ran; });
    }
  }
  EXPECT_EQ(ran, 5);
  EXPECT_EQ(last.get(), 5);
}

TEST(RenderThreadTest, CreationErrorsSurfaceFromTheConstructor) {
  if (std::getenv("TANDEM_EGL_PLATFORM") != nullptr) {
    GTEST_SKIP() << "platform forced by env";
  }
  RendererParams params;
  params.platform = "x11";
  EXPECT_THROW(RenderThread thread(params), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::render

// Per-frame cost of the off-screen renderer: draw (submit + glFinish) and readback, for a
// ~50k-triangle tabletop at 640x480 and 1280x960, plus the measurements behind the
// renderer's design choices (readback format, PBO, CPU row flip, buffer reuse).
// Usage: render_bench [frames]   (TANDEM_EGL_PLATFORM picks the EGL platform)

#include <GL/glcorearb.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <vector>

#include "render/draw_list.h"
#include "render/renderer.h"

namespace tandem::render {
namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/** CPU time of the whole process (all llvmpipe threads), ms: steadier than wall time on a
 * shared machine. */
double ProcessCpuMs() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec * 1e-3; };
  return ms(usage.ru_utime) + ms(usage.ru_stime);
}

double TimeMs(const std::function<void()>& f) {
  const Clock::time_point t0 = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/** Floor, table and a 5 x 2 grid of spheres of 5120 triangles each: ~51k triangles. */
std::vector<DrawItem> BenchScene(size_t& triangles) {
  scene::Scene world;
  world.table.X_WT = Eigen::Translation3d(0.9, 0, world.table.height_m);
  const auto sphere = std::make_shared<const scene::TriMesh>(scene::MakeSphere(0.05f, 64, 40));
  for (int i = 0; i < 10; ++i) {
    scene::SceneObject o;
    o.mesh = sphere;
    const int column = i % 5, row = i / 5;
    o.X_WO = Eigen::Translation3d(0.7 + 0.1 * column, -0.1 + 0.2 * row, 0.8);
    o.rgba = {0.2f + 0.08f * i, 0.5f, 0.9f - 0.08f * i, i == 3 ? 0.4f : 1.0f};
    o.label = static_cast<uint16_t>(i + 1);
    world.objects.push_back(o);
  }
  std::vector<DrawItem> items = BuildSceneDrawList(world, nullptr, nullptr);
  triangles = 0;
  for (const DrawItem& item : items) {
    triangles += item.mesh->triangle_count();
  }
  return items;
}

RenderRequest Request(int width, int height) {
  RenderRequest r;
  r.camera.intrinsics = CameraIntrinsics::FromHorizontalFov(width, height, 58.0 * M_PI / 180);
  r.camera.X_WC = LookAt({0.1, -0.5, 1.4}, {0.9, 0, 0.75});
  return r;
}

void BenchFrames(Renderer& renderer, const std::vector<DrawItem>& items, RenderRequest request,
                 const char* what, int frames) {
  RenderOutput out;
  renderer.Render(items, request, out);  // warm-up: uploads, shader JIT, first touch
  std::vector<double> draw, readback;
  const double cpu0 = ProcessCpuMs();
  for (int i = 0; i < frames; ++i) {
    renderer.Render(items, request, out);
    draw.push_back(renderer.last_timing().draw_ms);
    readback.push_back(renderer.last_timing().readback_ms);
  }
  const double cpu_per_frame = (ProcessCpuMs() - cpu0) / frames;
  std::printf("  %-28s draw %7.2f ms   readback %6.2f ms   cpu %6.2f ms/frame  (median of %d)\n",
              what, Median(draw), Median(readback), cpu_per_frame, frames);
}

/** Raw readback variants of the color target that Render() just left bound for reading. */
void BenchReadbackVariants(int width, int height, int frames) {
  std::vector<uint8_t> host(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  auto median_of = [&](const std::function<void()>& f) {
    std::vector<double> t;
    t.reserve(frames);
    for (int i = 0; i < frames; ++i) {
      t.push_back(TimeMs(f));
    }
    return Median(t);
  };
  const double rgb =
      median_of([&] { glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, host.data()); });
  const double rgba =
      median_of([&] { glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, host.data()); });
  GLuint pbo = 0;
  glGenBuffers(1, &pbo);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, pbo);
  glBufferData(GL_PIXEL_PACK_BUFFER, static_cast<GLsizeiptr>(host.size()), nullptr, GL_STREAM_READ);
  const double via_pbo = median_of([&] {
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, nullptr);
    const void* mapped = glMapBufferRange(
        GL_PIXEL_PACK_BUFFER, 0, static_cast<GLsizeiptr>(width) * height * 3, GL_MAP_READ_BIT);
    std::memcpy(host.data(), mapped, static_cast<size_t>(width) * height * 3);
    glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  });
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glDeleteBuffers(1, &pbo);
  std::printf("  color readback: RGB %.2f ms, RGBA %.2f ms, RGB via PBO + map %.2f ms%s\n", rgb,
              rgba, via_pbo, glGetError() == GL_NO_ERROR ? "" : " (GL error!)");
}

/** What a CPU row flip of all three outputs would cost (the renderer draws flipped instead). */
void BenchRowFlip(const RenderOutput& out, int frames) {
  std::vector<uint8_t> row;
  auto flip = [&row](uint8_t* data, size_t row_bytes, int rows) {
    row.resize(row_bytes);
    for (int top = 0, bottom = rows - 1; top < bottom; ++top, --bottom) {
      std::memcpy(row.data(), data + top * row_bytes, row_bytes);
      std::memcpy(data + top * row_bytes, data + bottom * row_bytes, row_bytes);
      std::memcpy(data + bottom * row_bytes, row.data(), row_bytes);
    }
  };
  RenderOutput copy = out;
  std::vector<double> t;
  t.reserve(frames);
  for (int i = 0; i < frames; ++i) {
    t.push_back(TimeMs([&] {
      const int w = copy.color.width(), h = copy.color.height();
      flip(copy.color.data(), w * 3, h);
      flip(reinterpret_cast<uint8_t*>(copy.depth_m.data()), w * 4, h);
      flip(reinterpret_cast<uint8_t*>(copy.labels.data()), w * 2, h);
    }));
  }
  std::printf("  CPU row flip of color+depth+labels (avoided): %.2f ms\n", Median(t));
}

void BenchFreshBuffers(Renderer& renderer, const std::vector<DrawItem>& items,
                       const RenderRequest& request, int frames) {
  std::vector<double> readback;
  for (int i = 0; i < frames; ++i) {
    RenderOutput fresh;  // new host buffers every frame: first-touch page faults
    renderer.Render(items, request, fresh);
    readback.push_back(renderer.last_timing().readback_ms);
  }
  std::printf("  readback into fresh buffers each frame: %.2f ms (reused: see above)\n",
              Median(readback));
}

int Main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  const std::unique_ptr<Renderer> renderer = Renderer::Create();
  size_t triangles = 0;
  const std::vector<DrawItem> items = BenchScene(triangles);
  std::printf("render_bench: %s\n  %zu items, %zu triangles\n",
              renderer->device_description().c_str(), items.size(), triangles);
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 960}}) {
    std::printf("%dx%d\n", w, h);
    RenderRequest request = Request(w, h);
    BenchFrames(*renderer, items, request, "color + depth + labels", frames);
    RenderRequest geometry = request;
    geometry.want_color = false;
    BenchFrames(*renderer, items, geometry, "depth + labels (no shading)", frames);
    RenderRequest color = request;
    color.want_depth = color.want_labels = false;
    BenchFrames(*renderer, items, color, "color only", frames);
    RenderOutput out;
    renderer->Render(items, request, out);
    BenchReadbackVariants(w, h, frames);
    BenchRowFlip(out, frames);
    BenchFreshBuffers(*renderer, items, request, std::min(frames, 10));
  }
  return 0;
}

}  // namespace
}  // namespace tandem::render

int main(int argc, char** argv) { return tandem::render::Main(argc, argv); }

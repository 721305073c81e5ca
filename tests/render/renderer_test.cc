#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/image_io.h"
#include "render/draw_list.h"

// Under the asan preset: GCC 12's LeakSanitizer crashes ("Tracer caught signal 11") reading
// glibc 2.36's dynamic TLS of Mesa's driver, which this binary loads on its main thread.
// Leak checking stays on without scanning TLS; glibc's own dlopen bookkeeping, then reported,
// is suppressed. (RenderThread's tests load the driver on a thread that exits: no issue.)
// The sanitizer runtime's documented hooks have reserved names.
extern "C" const char* __lsan_default_options() {  // NOLINT(bugprone-reserved-identifier)
  return "use_tls=0";
}
extern "C" const char* __lsan_default_suppressions() {  // NOLINT(bugprone-reserved-identifier)
  return "leak:add_to_global_resize\n";
}

namespace tandem::render {
namespace {

scene::MeshPtr BoxMesh(const Eigen::Vector3f& size_m) {
  return std::make_shared<const scene::TriMesh>(scene::MakeBox(size_m));
}

DrawItem Item(scene::MeshPtr mesh, const Eigen::Vector3d& p_WM, Eigen::Vector4f rgba,
              uint16_t label) {
  DrawItem item;
  item.mesh = std::move(mesh);
  item.X_WM = Eigen::Translation3d(p_WM);
  item.rgba = rgba;
  item.label = label;
  return item;
}

/** 320x240, f = 300 px, principal point off-center; camera frame = world frame. */
RenderRequest Request(int width = 320, int height = 240) {
  RenderRequest r;
  r.camera.intrinsics.width = width;
  r.camera.intrinsics.height = height;
  r.camera.intrinsics.fx_px = 300.0 * width / 320;
  r.camera.intrinsics.fy_px = 290.0 * width / 320;
  r.camera.intrinsics.cx_px = 0.5 * (width - 1) + 3.25;
  r.camera.intrinsics.cy_px = 0.5 * (height - 1) - 2.5;
  r.camera.near_m = 0.1;
  r.camera.far_m = 10.0;
  return r;
}

int Brightness(const ImageRgb8& image, int u, int v) {
  return image.at(u, v, 0) + image.at(u, v, 1) + image.at(u, v, 2);
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer_ = Renderer::Create().release(); }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
  }
  static Renderer* renderer_;
};
Renderer* RendererTest::renderer_ = nullptr;

// A box of 0.4 x 0.3 x 0.2 m centered at (0.05, -0.02, 2.0) in front of the camera: only its
// front face (z = 1.9 m) is visible, and its silhouette is that face's projection.
constexpr double kFrontZ = 1.9;
const Eigen::Vector3d kBoxCenter(0.05, -0.02, 2.0);
const Eigen::Vector3f kBoxSize(0.4f, 0.3f, 0.2f);

TEST_F(RendererTest, DepthLabelsAndEdgesMatchTheAnalyticProjection) {
  const RenderRequest request = Request();
  const std::vector<DrawItem> items = {
      Item(BoxMesh(kBoxSize), kBoxCenter, {0.9f, 0.2f, 0.1f, 1.0f}, 7)};
  RenderOutput out;
  renderer_->Render(items, request, out);
  const CameraIntrinsics& k = request.camera.intrinsics;
  ASSERT_EQ(out.depth_m.width(), 320);
  ASSERT_EQ(out.labels.height(), 240);

  // Center of the front face: the known z within 1e-4 m.
  const Eigen::Vector2d c = k.Project({kBoxCenter.x(), kBoxCenter.y(), kFrontZ});
  const int cu = static_cast<int>(std::lround(c.x())), cv = static_cast<int>(std::lround(c.y()));
  EXPECT_NEAR(out.depth_m.at(cu, cv), kFrontZ, 1e-4);
  EXPECT_EQ(out.labels.at(cu, cv), 7);

  // Edges: a pixel is covered when its center (integer u, v) lies inside the projection.
  const Eigen::Vector3d lo = kBoxCenter - 0.5 * kBoxSize.cast<double>();
  const Eigen::Vector3d hi = kBoxCenter + 0.5 * kBoxSize.cast<double>();
  const Eigen::Vector2d p_min = k.Project({lo.x(), lo.y(), kFrontZ});
  const Eigen::Vector2d p_max = k.Project({hi.x(), hi.y(), kFrontZ});
  int u_first = -1, u_last = -1, v_first = -1, v_last = -1;
  for (int u = 0; u < k.width; ++u) {
    if (out.labels.at(u, cv) == 7) {
      (u_first < 0 ? u_first : u_last) = u;
    }
  }
  for (int v = 0; v < k.height; ++v) {
    if (out.labels.at(cu, v) == 7) {
      (v_first < 0 ? v_first : v_last) = v;
    }
  }
  EXPECT_NEAR(u_first, p_min.x(), 1.0);
  EXPECT_NEAR(u_last, p_max.x(), 1.0);
  EXPECT_NEAR(v_first, p_min.y(), 1.0);
  EXPECT_NEAR(v_last, p_max.y(), 1.0);
  // The pixel-center convention exactly (no edge is within 0.02 px of an integer here).
  EXPECT_EQ(u_first, static_cast<int>(std::ceil(p_min.x())));
  EXPECT_EQ(u_last, static_cast<int>(std::floor(p_max.x())));
  EXPECT_EQ(v_first, static_cast<int>(std::ceil(p_min.y())));
  EXPECT_EQ(v_last, static_cast<int>(std::floor(p_max.y())));

  // Label only inside; depth is the face's z there and 0 (no hit) everywhere else.
  int labelled = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const bool inside = u >= u_first && u <= u_last && v >= v_first && v <= v_last;
      ASSERT_EQ(out.labels.at(u, v), inside ? 7 : 0) << u << "," << v;
      ASSERT_NEAR(out.depth_m.at(u, v), inside ? kFrontZ : 0.0, 1e-4) << u << "," << v;
      labelled += inside;
    }
  }
  EXPECT_EQ(labelled, (u_last - u_first + 1) * (v_last - v_first + 1));
  EXPECT_GT(labelled, 2000);
  // Color: the background outside, the (shaded, not black) box color inside.
  EXPECT_EQ(out.color.at(2, 2, 0), std::lround(request.background_rgb.x() * 255));
  EXPECT_GT(out.color.at(cu, cv, 0), 100);
  EXPECT_LT(out.color.at(cu, cv, 2), 60);
}

TEST_F(RendererTest, SideFacingTheLightIsBrighter) {
  RenderRequest request = Request();
  request.camera.X_WC = LookAt({1.5, -1.5, 1.2}, {0, 0, 0});
  request.light_dir_W = {-1.0f, 0.0f, 0.0f};  // travels along -x: lights the +x face
  const std::vector<DrawItem> items = {
      Item(BoxMesh({0.5f, 0.5f, 0.5f}), {0, 0, 0}, {0.7f, 0.7f, 0.7f, 1.0f}, 3)};
  RenderOutput out;
  renderer_->Render(items, request, out);
  const CameraIntrinsics& k = request.camera.intrinsics;
  const Eigen::Isometry3d X_CW = request.camera.X_WC.inverse();
  const Eigen::Vector2d lit = k.Project(X_CW * Eigen::Vector3d(0.25, 0, 0));
  const Eigen::Vector2d unlit = k.Project(X_CW * Eigen::Vector3d(0, -0.25, 0));
  const int lu = std::lround(lit.x()), lv = std::lround(lit.y());
  const int uu = std::lround(unlit.x()), uv = std::lround(unlit.y());
  ASSERT_EQ(out.labels.at(lu, lv), 3);
  ASSERT_EQ(out.labels.at(uu, uv), 3);
  EXPECT_GT(Brightness(out.color, lu, lv), Brightness(out.color, uu, uv) + 60);
  EXPECT_GT(Brightness(out.color, uu, uv), 3 * 40);  // the headlight: not black
}

TEST_F(RendererTest, TranslucentItemBlendsColorButOwnsDepthAndLabel) {
  const RenderRequest request = Request();
  const DrawItem back = Item(BoxMesh({1.0f, 1.0f, 0.2f}), {0, 0, 3.0}, {0.9f, 0.1f, 0.1f, 1}, 1);
  DrawItem front = Item(BoxMesh({0.3f, 0.3f, 0.2f}), {0, 0, 2.0}, {0.1f, 0.2f, 0.9f, 0.5f}, 2);
  DrawItem front_opaque = front;
  front_opaque.rgba.w() = 1.0f;
  RenderOutput back_only, opaque, blended;
  renderer_->Render({back}, request, back_only);
  renderer_->Render({back, front_opaque}, request, opaque);
  // Listed first on purpose: translucent items are drawn after opaque ones whatever the order.
  renderer_->Render({front, back}, request, blended);
  const Eigen::Vector2d c = request.camera.intrinsics.Project({0, 0, 1.9});
  const int u = std::lround(c.x()), v = std::lround(c.y());
  for (int ch = 0; ch < 3; ++ch) {
    const double expected = 0.5 * opaque.color.at(u, v, ch) + 0.5 * back_only.color.at(u, v, ch);
    EXPECT_NEAR(blended.color.at(u, v, ch), expected, 2.0) << "channel " << ch;
  }
  EXPECT_NE(blended.color.at(u, v, 0), back_only.color.at(u, v, 0));
  EXPECT_EQ(blended.labels.at(u, v), 2);
  EXPECT_NEAR(blended.depth_m.at(u, v), 1.9, 1e-4);
  EXPECT_EQ(blended.labels.at(5, 5), 0);
}

TEST_F(RendererTest, TextureShowsTheCheckerColors) {
  auto texture = std::make_shared<ImageRgb8>(2, 2, 3);
  const uint8_t texels[2][2][3] = {{{255, 0, 0}, {0, 255, 0}}, {{0, 0, 255}, {255, 255, 255}}};
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 2; ++u) {
      for (int ch = 0; ch < 3; ++ch) {
        texture->at(u, v, ch) = texels[v][u][ch];
      }
    }
  }
  scene::TriMesh box = scene::MakeBox({0.6f, 0.6f, 0.2f});
  box.texture = texture;
  DrawItem item = Item(std::make_shared<const scene::TriMesh>(std::move(box)), {0, 0, 2.0},
                       {0.5f, 0.5f, 0.5f, 1.0f}, 4);
  item.textured = true;
  RenderRequest request = Request();
  request.ambient = 1.0f;                    // color = texture exactly...
  request.light_dir_W = {1.0f, 0.0f, 0.0f};  // ...and no highlight on the face we see
  RenderOutput out;
  renderer_->Render({item}, request, out);
  // MakeBox's -z face: uv = ((x / h + 1) / 2, (1 - y / h) / 2) with h = 0.3 m; the quadrant
  // centers (x, y = +-0.15) sample the texel centers.
  for (const double x : {-0.15, 0.15}) {
    for (const double y : {-0.15, 0.15}) {
      const int tu = x > 0 ? 1 : 0, tv = y > 0 ? 0 : 1;
      const Eigen::Vector2d p = request.camera.intrinsics.Project({x, y, 1.9});
      const int u = std::lround(p.x()), v = std::lround(p.y());
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(out.color.at(u, v, ch), texels[tv][tu][ch], 4) << x << "," << y << " ch " << ch;
      }
    }
  }
}

TEST_F(RendererTest, ResizesBetweenCallsAndSkipsUnwantedOutputs) {
  const std::vector<DrawItem> items = {Item(BoxMesh(kBoxSize), kBoxCenter, {1, 1, 1, 1}, 5)};
  RenderOutput out;
  for (const int width : {320, 160, 640, 320}) {
    const RenderRequest request = Request(width, width * 3 / 4);
    renderer_->Render(items, request, out);
    ASSERT_EQ(out.color.width(), width);
    ASSERT_EQ(out.depth_m.height(), width * 3 / 4);
    const Eigen::Vector2d c = request.camera.intrinsics.Project({0.05, -0.02, kFrontZ});
    EXPECT_NEAR(out.depth_m.at(std::lround(c.x()), std::lround(c.y())), kFrontZ, 1e-4);
  }
  RenderRequest depth_only = Request();
  depth_only.want_color = false;
  depth_only.want_labels = false;
  renderer_->Render(items, depth_only, out);
  EXPECT_TRUE(out.color.empty());
  EXPECT_TRUE(out.labels.empty());
  const Eigen::Vector2d c = depth_only.camera.intrinsics.Project({0.05, -0.02, kFrontZ});
  EXPECT_NEAR(out.depth_m.at(std::lround(c.x()), std::lround(c.y())), kFrontZ, 1e-4);
  EXPECT_GE(renderer_->last_timing().draw_ms, 0.0);
}

TEST_F(RendererTest, RejectsBadCameras) {
  RenderRequest request = Request();
  request.camera.near_m = 0;
  RenderOutput out;
  EXPECT_THROW(renderer_->Render({}, request, out), std::invalid_argument);
  request = Request();
  request.camera.intrinsics.fx_px = -1;
  try {
    renderer_->Render({}, request, out);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fx_px"), std::string::npos) << e.what();
  }
}

TEST_F(RendererTest, MeshCacheDropsUnreferencedMeshes) {
  renderer_->TrimMeshCache();
  const size_t before = renderer_->cached_mesh_count();
  RenderOutput out;
  {
    std::vector<DrawItem> items = {Item(BoxMesh(kBoxSize), kBoxCenter, {1, 1, 1, 1}, 1)};
    renderer_->Render(items, Request(), out);
    renderer_->Render(items, Request(), out);  // same pointer: uploaded once
    EXPECT_EQ(renderer_->cached_mesh_count(), before + 1);
    renderer_->TrimMeshCache();  // still referenced by items
    EXPECT_EQ(renderer_->cached_mesh_count(), before + 1);
  }
  renderer_->TrimMeshCache();
  EXPECT_EQ(renderer_->cached_mesh_count(), before);
}

TEST(RendererCreateTest, UnknownPlatformNamesIt) {
  if (std::getenv("TANDEM_EGL_PLATFORM") != nullptr) {
    GTEST_SKIP() << "platform forced by env";
  }
  RendererParams params;
  params.platform = "wayland";
  try {
    Renderer::Create(params);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wayland"), std::string::npos) << e.what();
  }
}

TEST(RendererCreateTest, MsaaKeepsDepthAndLabelsInside) {
  RendererParams params;
  params.msaa_samples = 4;
  const std::unique_ptr<Renderer> renderer = Renderer::Create(params);
  const RenderRequest request = Request();
  RenderOutput out;
  renderer->Render({Item(BoxMesh(kBoxSize), kBoxCenter, {1, 1, 1, 1}, 9)}, request, out);
  const Eigen::Vector2d c = request.camera.intrinsics.Project({0.05, -0.02, kFrontZ});
  const int u = std::lround(c.x()), v = std::lround(c.y());
  EXPECT_NEAR(out.depth_m.at(u, v), kFrontZ, 1e-4);
  EXPECT_EQ(out.labels.at(u, v), 9);
  EXPECT_EQ(out.labels.at(3, 3), 0);
}

TEST_F(RendererTest, WritesAPngOfATabletopScene) {
  scene::Scene world;
  world.table.X_WT = Eigen::Translation3d(0.9, 0, world.table.height_m);
  world.table.label = 3;
  scene::SceneObject cup;
  cup.mesh = std::make_shared<const scene::TriMesh>(scene::MakeCylinder(0.05f, 0.12f));
  cup.X_WO = Eigen::Translation3d(0.8, 0.1, 0.81);
  cup.rgba = {0.85f, 0.2f, 0.15f, 1.0f};
  cup.label = 1;
  scene::SceneObject glass = cup;
  glass.mesh = std::make_shared<const scene::TriMesh>(scene::MakeSphere(0.07f));
  glass.X_WO = Eigen::Translation3d(0.95, -0.15, 0.82);
  glass.rgba = {0.6f, 0.8f, 1.0f, 1.0f};
  glass.material = scene::Material::kTranslucent;
  glass.label = 2;
  world.objects = {cup, glass};
  RenderRequest request = Request(640, 480);
  request.camera.X_WC = LookAt({0.0, -0.6, 1.5}, {0.9, 0, 0.75});
  RenderOutput out;
  renderer_->Render(BuildSceneDrawList(world, nullptr, nullptr), request, out);
  const std::filesystem::path path = std::filesystem::path(TANDEM_TEST_OUTPUT_DIR) / "tabletop.png";
  WriteFileBytes(path, EncodePng(out.color));
  EXPECT_TRUE(std::filesystem::exists(path));
  // All three labels are visible from here.
  int seen[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < out.labels.size(); ++i) {
    seen[std::min<int>(out.labels.data()[i], 3)]++;
  }
  EXPECT_GT(seen[1], 100);
  EXPECT_GT(seen[2], 100);
  EXPECT_GT(seen[3], 10000);
}

}  // namespace
}  // namespace tandem::render

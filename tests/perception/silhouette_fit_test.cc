// Glass fitted from its outline (issue 12, item 4): with the Kinect model the red glass and
// the wine glass give almost no depth, so FitObject stands each model on the support where the
// selection's lowest row meets it and scores the projected silhouette. The default scene as
// the head camera sees it; the label image plays the operator's selection, the scene file is
// used only to judge the pose.
#include "perception/silhouette_fit.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "../test_utilities/default_world.h"
#include "grasp/object_database.h"
#include "perception/object_fitter.h"
#include "render/render_thread.h"
#include "sensor/head_camera.h"

namespace tandem::perception {
namespace {

struct Frame {
  testing::DefaultWorld w = testing::DefaultWorld::Load();
  Snapshot snap;
};

Frame See() {
  Frame f;
  render::RenderThread render(render::RendererParams{});
  const sensor::HeadCamera camera(f.w.scene, *f.w.robot, render,
                                  sensor::RgbdCameraParams::Kinect());
  std::vector<Eigen::Isometry3d> X_WO;
  for (const auto& o : f.w.scene.objects) X_WO.push_back(o.X_WO);
  f.snap = camera.Capture(f.w.q_home, X_WO, /*noise=*/true, 11);
  return f;
}

Image<uint8_t> MaskOf(const Snapshot& snap, uint16_t label) {
  Image<uint8_t> m(snap.color.width(), snap.color.height(), 1, 0);
  for (size_t i = 0; i < m.vector().size(); ++i) {
    if (snap.labels->vector()[i] == label) m.vector()[i] = 255;
  }
  return m;
}

TEST(SilhouetteFit, GlassesAreFittedFromTheirOutlineOnTheTable) {
  const Frame f = See();
  const grasp::ObjectDatabase db = grasp::ObjectDatabase::FromScene(f.w.scene);
  for (const std::string name : {"red_glass", "wine_glass"}) {
    SCOPED_TRACE(name);
    const auto it = std::find_if(f.w.scene.objects.begin(), f.w.scene.objects.end(),
                                 [&](const scene::SceneObject& o) { return o.name == name; });
    ASSERT_NE(it, f.w.scene.objects.end());
    const Image<uint8_t> mask = MaskOf(f.snap, it->label);
    const ObjectFit fit = FitObject(f.snap, mask, db.point_models());
    std::printf("%s: %s via %s, %d of %d pixels with depth, IoU %.3f, %.1f ms\n", name.c_str(),
                fit.best.model.c_str(), fit.method.c_str(), fit.mask_points, fit.mask_pixels,
                fit.best.fitness, fit.timing.total_ms);
    EXPECT_EQ(fit.method, "silhouette");
    EXPECT_LT(fit.mask_points, 0.35 * fit.mask_pixels) << "glass should give little depth";
    ASSERT_EQ(fit.status, ObjectFitStatus::kOk) << fit.message;
    EXPECT_EQ(fit.best.model, name);
    EXPECT_GE(fit.best.fitness, 0.8);
    // Judged against the scene file: on the table, within 1.5 cm of where it stands.
    EXPECT_LT((fit.best.X_WO.translation() - it->X_WO.translation()).norm(), 0.015);
    EXPECT_GT(fit.best.X_WO.linear()(2, 2), 0.99) << "upright";
    // The true pose's silhouette matches at least as well as a pose 3 cm off.
    const PointModel& m = db.point_models()[fit.model_index];
    Eigen::Isometry3d off = it->X_WO;
    off.translation().y() += 0.03;
    EXPECT_GT(SilhouetteIou(f.snap, mask, m, it->X_WO), SilhouetteIou(f.snap, mask, m, off));
  }
}

TEST(SilhouetteFit, OpaqueObjectsKeepThePointFitAndBadInputIsRefused) {
  const Frame f = See();
  const grasp::ObjectDatabase db = grasp::ObjectDatabase::FromScene(f.w.scene);
  const auto& cup = f.w.scene.objects[1];
  ASSERT_EQ(cup.name, "coffee_cup");
  const ObjectFit fit = FitObject(f.snap, MaskOf(f.snap, cup.label), db.point_models());
  EXPECT_EQ(fit.method, "points");
  EXPECT_EQ(fit.status, ObjectFitStatus::kOk) << fit.message;
  const SupportPlane table{Eigen::Vector3d::UnitZ(), 0.75};
  const Image<uint8_t> empty(f.snap.color.width(), f.snap.color.height(), 1, 0);
  EXPECT_THROW(FitSilhouette(f.snap, empty, table, db.point_models()), std::invalid_argument);
  const Image<uint8_t> small(10, 10, 1, 255);
  EXPECT_THROW(FitSilhouette(f.snap, small, table, db.point_models()), std::invalid_argument);
  SilhouetteFitParams bad;
  bad.min_iou = 0;
  try {
    FitSilhouette(f.snap, MaskOf(f.snap, cup.label), table, db.point_models(), bad);
    ADD_FAILURE() << "accepted min_iou 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_iou"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::perception

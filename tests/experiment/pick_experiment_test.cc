// Paper 000's experiment protocol (experiment/pick_experiment.h) on a small run: one scene, two
// objects; the simulated operator's click simulator against brute force; the generated layouts.
#include "experiment/pick_experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "../test_utilities/temp_dir.h"
#include "app/wire_experiment.h"
#include "app/wire_outcomes.h"
#include "perception/simulated_operator.h"

namespace tandem::experiment {
namespace {

namespace tp = perception;

// The click simulator's pick, by brute force: for every error pixel the squared distance to
// the nearest pixel outside its region (the image border counts as outside).
TEST(ClickSimulatorTest, PicksTheInteriorMostErrorPixelAsBruteForceDoes) {
  std::mt19937_64 rng(5);
  tp::ClickSimulator sim;
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 23 + trial % 5, h = 17 + trial % 3;
    Image<uint8_t> truth(w, h, 1, 0), mask(w, h, 1, 0);
    // Blobs: a truth disc and a shifted mask disc, plus random ignored pixels.
    const double cx = 8 + rng() % 8, cy = 6 + rng() % 5, r = 4 + rng() % 4;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        truth.at(u, v) = std::hypot(u - cx, v - cy) <= r ? 255 : 0;
        mask.at(u, v) = std::hypot(u - cx - 3, v - cy + 1) <= r + 1 ? 255 : 0;
        if (rng() % 17 == 0) truth.at(u, v) = tp::kTruthIgnore;
      }
    }
    int64_t best = 0;
    int bu = -1, bv = -1;
    bool best_fg = true;
    for (int k = 0; k < 2; ++k) {
      auto error = [&](int u, int v) {
        if (u < 0 || v < 0 || u >= w || v >= h) return false;
        const bool p = mask.at(u, v) != 0;
        return k == 0 ? truth.at(u, v) == 255 && !p : truth.at(u, v) == 0 && p;
      };
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if (!error(u, v)) continue;
          int64_t d2 = INT64_MAX;
          for (int y = -1; y <= h; ++y)
            for (int x = -1; x <= w; ++x)
              if (!error(x, y)) d2 = std::min<int64_t>(d2, (x - u) * (x - u) + (y - v) * (y - v));
          if (d2 > best) best = d2, bu = u, bv = v, best_fg = k == 0;
        }
      }
    }
    const auto c = sim.Next(mask, truth);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->u, bu) << trial;
    EXPECT_EQ(c->v, bv) << trial;
    EXPECT_EQ(c->label == tp::StrokeLabel::kForeground, best_fg) << trial;
    EXPECT_DOUBLE_EQ(c->depth_px, std::sqrt(static_cast<double>(best))) << trial;
  }
  // Nothing wrong: no correction.
  Image<uint8_t> same(9, 7, 1, 255);
  EXPECT_FALSE(sim.Next(same, same).has_value());
}

TEST(ExperimentScenesTest, LayoutsAreDeterministicKeepFootprintsApartAndOnTheTable) {
  const scene::Scene base = scene::LoadSceneFile(scene::DefaultScenePath());
  const auto a = GenerateExperimentScenes(base, 4, 3);
  const auto b = GenerateExperimentScenes(base, 4, 3);
  const auto c = GenerateExperimentScenes(base, 4, 4);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0].kind, LayoutKind::kDefault);
  EXPECT_EQ(a[1].kind, LayoutKind::kClose);
  EXPECT_EQ(a[2].kind, LayoutKind::kOccluded);
  EXPECT_EQ(a[3].kind, LayoutKind::kRandom);
  bool differs = false;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].scene.objects.size(), base.objects.size());
    for (size_t i = 0; i < base.objects.size(); ++i) {
      const auto& o = a[k].scene.objects[i];
      EXPECT_TRUE(o.X_WO.isApprox(b[k].scene.objects[i].X_WO)) << a[k].name << " " << o.name;
      differs = differs || !o.X_WO.isApprox(c[k].scene.objects[i].X_WO);
      // Upright, standing on the top, inside it.
      const Eigen::Vector3d p_T = a[k].scene.table.X_WT.inverse() * o.X_WO.translation();
      EXPECT_NEAR(o.X_WO.linear().col(2).z(), 1.0, 1e-9) << o.name;
      double min_z = 1e9;
      for (const auto& q : o.mesh->positions) min_z = std::min(min_z, double{q.z()});
      EXPECT_NEAR(p_T.z() + min_z, 0.0, 1e-6) << o.name;
      EXPECT_LT(std::abs(p_T.x()), 0.5 * base.table.size_m.x()) << o.name;
      EXPECT_LT(std::abs(p_T.y()), 0.5 * base.table.size_m.y()) << o.name;
    }
    if (k == 0) continue;
    // No two footprints overlap (the meshes' vertices, in the table plane).
    for (size_t i = 0; i < base.objects.size(); ++i) {
      for (size_t j = i + 1; j < base.objects.size(); ++j) {
        double ri = 0, rj = 0;
        for (const auto& p : base.objects[i].mesh->positions)
          ri = std::max(ri, std::hypot(double{p.x()}, double{p.y()}));
        for (const auto& p : base.objects[j].mesh->positions)
          rj = std::max(rj, std::hypot(double{p.x()}, double{p.y()}));
        const double d =
            (a[k].scene.objects[i].X_WO.translation() - a[k].scene.objects[j].X_WO.translation())
                .head<2>()
                .norm();
        EXPECT_GE(d, ri + rj) << a[k].name << ": " << base.objects[i].name << " / "
                              << base.objects[j].name;
      }
    }
  }
  EXPECT_TRUE(differs) << "another seed gives other layouts";
  EXPECT_THROW(GenerateExperimentScenes(base, 0, 1), std::invalid_argument);
}

TEST(ExperimentTest, OneSceneTwoObjectsRunsTheWholeProtocol) {
  ExperimentParams p;
  p.scenes = 1;
  p.seed = 2;
  p.objects = {"coffee_cup", "soup_can"};
  p.scene_dir = tandem::testing::UniqueTempDir("experiment_test");
  int progress_calls = 0;
  const ExperimentResult r = RunExperiment(p, [&](const ExperimentTrial&) { ++progress_calls; });
  ASSERT_EQ(r.scenes.size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(r.scenes[0].file));
  ASSERT_EQ(r.trials.size(), 2u);
  EXPECT_EQ(progress_calls, 2);
  std::set<std::string> seen;
  for (const ExperimentTrial& t : r.trials) {
    SCOPED_TRACE(t.object);
    seen.insert(t.object);
    std::printf(
        "%s: rect %d,%d %dx%d strokes %d IoU %.3f (rect %.3f) fit %s %s %.3f err %.1f mm"
        " -> %s lifted %d placed %d, %d grasps tried, %d executed, drive '%s'  %s\n",
        t.object.c_str(), t.selection.rect.x, t.selection.rect.y, t.selection.rect.width,
        t.selection.rect.height, t.selection.strokes, t.selection.iou,
        t.selection.iou_trace.front(), t.fit_status.c_str(), t.fit_model.c_str(), t.fitness,
        1e3 * t.position_error_m, t.status.c_str(), t.lifted, t.placed, t.grasps_planned,
        t.grasps_executed, t.drive_status ? task::StatusName(*t.drive_status) : "",
        t.reason.c_str());
    // The selection ran: visible object, a rectangle around its box, one IoU per request,
    // strokes until the target or the budget.
    ASSERT_TRUE(t.visible);
    EXPECT_GT(t.selection.truth_px, 100);
    EXPECT_GT(t.selection.rect.width, 0);
    ASSERT_EQ(t.selection.iou_trace.size(), static_cast<size_t>(t.selection.strokes) + 1);
    EXPECT_DOUBLE_EQ(t.selection.iou, t.selection.iou_trace.back());
    EXPECT_LE(t.selection.strokes, p.operator_params.max_strokes);
    EXPECT_EQ(t.selection.reached, t.selection.iou >= p.operator_params.target_iou);
    if (!t.selection.reached) {
      EXPECT_EQ(t.selection.strokes, p.operator_params.max_strokes);
    }
    // These two opaque front-row objects reach the operator's target IoU within the stroke
    // budget (issue 10, item 2: not merely "some overlap").
    EXPECT_TRUE(t.selection.reached) << "IoU " << t.selection.iou;
    EXPECT_GE(t.selection.iou, p.operator_params.target_iou);
    EXPECT_GT(t.selection.segment_ms, 0.0);
    // The fit ran and, for these two opaque objects in the front row, found them.
    EXPECT_EQ(t.fit_status, "ok") << t.reason;
    EXPECT_TRUE(t.model_correct) << t.fit_model;
    EXPECT_LT(t.position_error_m, 0.02);
    // A pick outcome judged by physics: the fitted grasps were tried in a physics world.
    EXPECT_GE(t.grasps_planned, 1);
    EXPECT_FALSE(t.status.empty());
    ASSERT_TRUE(t.pick.has_value());
    const auto pick = app::PickOutcomeJson(*t.pick);
    EXPECT_EQ(pick["object"], t.object);
    EXPECT_EQ(pick["lifted"].get<bool>(), t.lifted);
    // Success is paper 000's: lifted. Both are: the fitted model's grasps lift them.
    EXPECT_EQ(t.status, "success") << t.reason;
    EXPECT_TRUE(t.lifted) << t.reason;
  }
  EXPECT_EQ(seen, (std::set<std::string>{"coffee_cup", "soup_can"}));
  // The report: both tables name the objects and the scene; the JSON has every trial.
  const std::string tables = ExperimentTables(r);
  std::printf("%s", tables.c_str());
  EXPECT_NE(tables.find("coffee_cup"), std::string::npos);
  EXPECT_NE(tables.find("s1-default"), std::string::npos);
  const auto j = nlohmann::json::parse(app::ExperimentToJson(r));
  EXPECT_EQ(j["trials"].size(), 2u);
  EXPECT_EQ(j["per_object"].size(), 2u);
  EXPECT_EQ(j["all"]["trials"], 2);
  // Unknown objects name the field.
  ExperimentParams bad = p;
  bad.objects = {"teapot"};
  try {
    RunExperiment(bad);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("objects: no object 'teapot'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tandem::experiment

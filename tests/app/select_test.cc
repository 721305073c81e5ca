// Model fitting on rendered snapshots of the default scene (issue 3: "tandem select on a
// snapshot of each of the eight household objects fits the right model with a pose error
// under 1 cm and 10 degrees, and returns its grasps"), through the library and the CLI.
//
// Pose error: position = distance between the fitted and the true origin of frame O (the
// center of the object's base). Rotation: for a model without symmetry the angle of
// R_true^T R_fit; for a rotationally symmetric model (a surface of revolution about z_O,
// ModelSymmetry::kRotationalZ) any yaw about z_O is the same object, so only the angle
// between the true and fitted z_O axes counts.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../test_utilities/temp_dir.h"
#include "app/selection_fitter.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "perception/object_fitter.h"
#include "sensor/snapshot_io.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using perception::ModelSymmetry;

fs::path GraspCache() { return fs::temp_directory_path() / "tandem_select_test_grasps"; }

Image<uint8_t> LabelMask(const Snapshot& snap, uint16_t label, int* area) {
  Image<uint8_t> mask(snap.labels->width(), snap.labels->height(), 1, 0);
  *area = 0;
  for (int v = 0; v < mask.height(); ++v)
    for (int u = 0; u < mask.width(); ++u)
      if (snap.labels->at(u, v) == label) mask.at(u, v) = 255, ++*area;
  return mask;
}

double AngleError(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& fit,
                  ModelSymmetry symmetry) {
  if (symmetry == ModelSymmetry::kRotationalZ) {
    const double c = truth.linear().col(2).dot(fit.linear().col(2));
    return std::acos(std::clamp(c, -1.0, 1.0));
  }
  return Eigen::AngleAxisd(truth.linear().transpose() * fit.linear()).angle();
}

struct Fixture {
  std::unique_ptr<Workstation> ws;
  std::shared_ptr<const Snapshot> clean, noisy;
  std::shared_ptr<const grasp::ObjectDatabase> db;
};

const Fixture& Scene() {
  static const Fixture f = [] {
    Fixture f;
    WorkstationParams p;
    p.scene_path = fs::path(TANDEM_SOURCE_DIR) / "scenes/default.json";
    f.ws = std::make_unique<Workstation>(p);
    f.clean = f.ws->TakeSnapshot(/*noise=*/false, std::nullopt);
    f.noisy = f.ws->TakeSnapshot(/*noise=*/true, std::nullopt);
    grasp::ObjectDatabaseParams dp;
    dp.grasp_cache_dir = GraspCache();
    f.db = std::make_shared<const grasp::ObjectDatabase>(
        grasp::ObjectDatabase::FromScene(f.ws->scene(), dp));
    return f;
  }();
  return f;
}

TEST(Select, DatabaseHasTheEightHouseholdModels) {
  const auto& f = Scene();
  ASSERT_EQ(f.db->size(), 8u);
  for (const auto& o : f.ws->scene().objects) EXPECT_NE(f.db->Find(o.name), nullptr) << o.name;
}

// Noise-free snapshot, ground-truth masks from the label image.
TEST(Select, EachHouseholdObjectFitsWithin1cmAnd10Degrees) {
  const auto& f = Scene();
  for (const auto& obj : f.ws->scene().objects) {
    int area = 0;
    const Image<uint8_t> mask = LabelMask(*f.clean, obj.label, &area);
    ASSERT_GT(area, 300) << obj.name << " is not in view of the head camera";
    const perception::ObjectFit fit = perception::FitObject(*f.clean, mask, f.db->point_models());
    ASSERT_EQ(fit.status, perception::ObjectFitStatus::kOk) << obj.name << ": " << fit.message;
    EXPECT_EQ(fit.best.model, obj.name);
    ASSERT_GE(fit.model_index, 0) << obj.name;
    const grasp::ObjectModel* model = &f.db->models()[fit.model_index];
    const ModelSymmetry symmetry = f.db->point_models()[fit.model_index].symmetry;
    const double dp = (fit.best.X_WO.translation() - obj.X_WO.translation()).norm();
    const double da = AngleError(obj.X_WO, fit.best.X_WO, symmetry) * 180 / M_PI;
    EXPECT_LT(dp, 0.01) << obj.name;
    EXPECT_LT(da, 10.0) << obj.name;
    const SelectionFit sel = ToSelectionFit(fit, *f.db);
    EXPECT_EQ(sel.status, "ok");
    EXPECT_EQ(sel.grasps.size(), model->grasps.size()) << obj.name;
    EXPECT_FALSE(sel.grasps.empty()) << obj.name << " has no grasps";
    for (const auto& g : sel.grasps) EXPECT_NEAR(g.approach_W.norm(), 1.0, 1e-9);
    std::printf(
        "[select] %-15s area %6d px, points %5d/%5d, fitness %.3f (next %.3f), "
        "error %.1f mm %.2f deg (%s), %zu grasps, %.0f ms\n",
        obj.name.c_str(), area, fit.used_points, fit.mask_points, fit.best.fitness,
        fit.scores.size() > 1 ? fit.scores[1].fitness : 0.0, dp * 1000, da,
        perception::SymmetryName(symmetry), sel.grasps.size(), fit.timing.total_ms);
  }
}

// The same with the Kinect depth model: opaque objects fit as well; the glasses keep ~5% of
// their readings (translucent), so only a fit or a no_fit status is asked of them.
TEST(Select, NoisyDepthOpaqueObjectsFit) {
  const auto& f = Scene();
  for (const auto& obj : f.ws->scene().objects) {
    int area = 0;
    const Image<uint8_t> mask = LabelMask(*f.noisy, obj.label, &area);
    const perception::ObjectFit fit = perception::FitObject(*f.noisy, mask, f.db->point_models());
    const bool glass = obj.material == scene::Material::kTranslucent;
    const double dp = (fit.best.X_WO.translation() - obj.X_WO.translation()).norm();
    std::printf("[select noisy] %-15s %s %s fitness %.3f, error %.1f mm, %.0f ms\n",
                obj.name.c_str(), perception::ObjectFitStatusName(fit.status),
                fit.best.model.c_str(), fit.best.fitness, dp * 1000, fit.timing.total_ms);
    if (glass) {
      EXPECT_NE(fit.status, perception::ObjectFitStatus::kCancelled);
      if (fit.status == perception::ObjectFitStatus::kOk) {
        EXPECT_EQ(fit.best.model, obj.name) << "a wrong model must not pass as ok";
      }
      continue;
    }
    ASSERT_EQ(fit.status, perception::ObjectFitStatus::kOk) << obj.name << ": " << fit.message;
    EXPECT_EQ(fit.best.model, obj.name);
    EXPECT_LT(dp, 0.01) << obj.name;
  }
}

TEST(Select, HookReturnsTheFitAndNoFitForTheTable) {
  const auto& f = Scene();
  const FitHook hook = MakeFitHook(f.db);
  const auto& cup = f.ws->scene().objects[1];
  int area = 0;
  auto sel = hook(*f.clean, LabelMask(*f.clean, cup.label, &area), CancelToken{});
  ASSERT_TRUE(sel.has_value());
  EXPECT_EQ(sel->status, "ok");
  EXPECT_EQ(sel->model, cup.name);
  EXPECT_FALSE(sel->grasps.empty());
  // A patch of bare table is no object: no_fit, a status.
  Image<uint8_t> table(f.clean->color.width(), f.clean->color.height(), 1, 0);
  const uint16_t table_label = f.ws->scene().table.label;
  int n = 0;
  for (int v = 0; v < table.height() && n < 3000; ++v)
    for (int u = 0; u < table.width() && n < 3000; ++u)
      if (f.clean->labels->at(u, v) == table_label) table.at(u, v) = 255, ++n;
  sel = hook(*f.clean, table, CancelToken{});
  ASSERT_TRUE(sel.has_value());
  EXPECT_EQ(sel->status, "no_fit") << sel->model;
  EXPECT_TRUE(sel->grasps.empty());
  const CancelToken cancelled = CancelToken::Make();
  cancelled.Cancel();
  sel = hook(*f.clean, LabelMask(*f.clean, cup.label, &area), cancelled);
  ASSERT_TRUE(sel.has_value());
  EXPECT_NE(sel->status, "ok");
}

// Issue 9, item 8: the red glass's clean mask fits nothing because the sensor sees little of
// it; the advice says so instead of "refine the mask". The table patch (full depth) is told
// the mask may be refined.
TEST(Select, ANoFitSaysWhetherRefiningTheMaskCanHelp) {
  const auto& f = Scene();
  const FitHook hook = MakeFitHook(f.db);
  const scene::SceneObject* glass = nullptr;
  for (const auto& o : f.ws->scene().objects)
    if (o.name == "red_glass") glass = &o;
  ASSERT_NE(glass, nullptr);
  int area = 0;
  const Image<uint8_t> mask = LabelMask(*f.noisy, glass->label, &area);
  ASSERT_GT(area, 1000);
  const double coverage = DepthCoverage(*f.noisy, mask);
  const auto sel = hook(*f.noisy, mask, CancelToken{});
  ASSERT_TRUE(sel.has_value());
  std::printf("red glass: %d px, %.0f %% with depth: %s: %s\n", area, 100 * coverage,
              sel->status.c_str(), sel->message.c_str());
  // Structured light mostly misses the translucent glass (scene::Material::kTranslucent), so
  // it is fitted by its outline standing on the table (issue 12, item 4).
  EXPECT_LT(coverage, 0.6);
  ASSERT_EQ(sel->status, "ok") << sel->message;
  EXPECT_EQ(sel->model, "red_glass");
  // A sliver of it (4 px wide) is no model's outline, and more strokes cannot bring depth.
  Image<uint8_t> sliver(mask.width(), mask.height(), 1, 0);
  int u_mid = 0, n = 0;
  for (int v = 0; v < mask.height(); ++v)
    for (int u = 0; u < mask.width(); ++u)
      if (mask.at(u, v)) u_mid += u, ++n;
  u_mid /= std::max(1, n);
  for (int v = 0; v < mask.height(); ++v)
    for (int u = u_mid - 2; u < u_mid + 2; ++u) sliver.at(u, v) = mask.at(u, v);
  const auto thin = hook(*f.noisy, sliver, CancelToken{});
  ASSERT_TRUE(thin.has_value());
  ASSERT_EQ(thin->status, "no_fit") << thin->model;
  EXPECT_NE(thin->message.find("will not help"), std::string::npos) << thin->message;
  EXPECT_EQ(NoFitAdvice("m", 0.9).find("will not help"), std::string::npos);
  EXPECT_NE(NoFitAdvice("m", 0.9).find("refine the mask"), std::string::npos);
  EXPECT_NE(NoFitAdvice("m", 0.2).find("only 20 %"), std::string::npos);
  Image<uint8_t> none(mask.width(), mask.height(), 1, 0);
  EXPECT_EQ(DepthCoverage(*f.noisy, none), 0);
}

int RunShell(const std::string& cmd, std::string* out) {
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  out->clear();
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out->append(buf, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// `tandem snapshot` then `tandem select` on its folder with the cup's bounding rectangle.
TEST(Select, CliSnapshotThenSelect) {
  const fs::path dir = tandem::testing::UniqueTempDir("select_cli");
  const std::string bin = TANDEM_BIN;
  std::string out;
  ASSERT_EQ(RunShell(bin + " snapshot --no-noise --out " + (dir / "snap").string() + " 2>/dev/null",
                     &out),
            0);
  const Snapshot snap = sensor::ReadSnapshotFiles(dir / "snap");
  const auto& names = snap.label_names;
  const uint16_t cup =
      static_cast<uint16_t>(std::find(names.begin(), names.end(), "coffee_cup") - names.begin());
  ASSERT_LT(cup, names.size());
  int u0 = 1 << 30, v0 = 1 << 30, u1 = -1, v1 = -1;
  for (int v = 0; v < snap.labels->height(); ++v)
    for (int u = 0; u < snap.labels->width(); ++u)
      if (snap.labels->at(u, v) == cup)
        u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
  ASSERT_GE(u1, 0);
  const int m = 6;  // the rectangle a person drags: a few pixels around the object
  const std::string rect = std::to_string(u0 - m) + "," + std::to_string(v0 - m) + "," +
                           std::to_string(u1 - u0 + 1 + 2 * m) + "," +
                           std::to_string(v1 - v0 + 1 + 2 * m);
  const std::string cmd = bin + " select --snapshot " + (dir / "snap").string() + " --rect " +
                          rect + " --grasp-cache " + GraspCache().string() + " 2>/dev/null";
  ASSERT_EQ(RunShell(cmd, &out), 0) << cmd;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["status"], "ok") << out.substr(0, 2000);
  EXPECT_EQ(j["model"], "coffee_cup");
  ASSERT_TRUE(j["pose"].is_object());
  EXPECT_EQ(j["pose"]["xyz"].size(), 3u);
  EXPECT_EQ(j["pose"]["quat_wxyz"].size(), 4u);
  EXPECT_GT(j["fitness"].get<double>(), 0.6);
  ASSERT_GT(j["grasps"].size(), 0u);
  const auto& g = j["grasps"][0];
  for (const char* key : {"pose", "approach", "width_m", "score"}) EXPECT_TRUE(g.contains(key));
  EXPECT_TRUE(j["timing_ms"].contains("fit"));
  // The same frame through --color/--depth/--intrinsics (snapshot.json carries X_WC).
  const std::string files = bin + " select --color " + (dir / "snap/color.png").string() +
                            " --depth " + (dir / "snap/depth.png").string() + " --intrinsics " +
                            (dir / "snap/snapshot.json").string() + " --rect " + rect +
                            " --models coffee_cup,soup_can --grasp-cache " + GraspCache().string() +
                            " 2>/dev/null";
  ASSERT_EQ(RunShell(files, &out), 0) << files;
  EXPECT_EQ(nlohmann::json::parse(out)["model"], "coffee_cup");
  // Bad input: usage errors (2) and a bad file (1), never a crash.
  EXPECT_EQ(RunShell(bin + " select --snapshot " + (dir / "snap").string() + " 2>/dev/null", &out),
            2);
  EXPECT_EQ(RunShell(bin + " select --snapshot " + (dir / "snap").string() + " --rect " + rect +
                         " --models no_such_thing 2>/dev/null",
                     &out),
            2);
  EXPECT_EQ(RunShell(bin + " select --color " + (dir / "snap/color.png").string() + " --rect " +
                         rect + " 2>/dev/null",
                     &out),
            2);
  EXPECT_EQ(RunShell(bin + " select --snapshot " + (dir / "missing").string() + " --rect 1,1,5,5" +
                         " 2>/dev/null",
                     &out),
            1);
}

}  // namespace
}  // namespace tandem::app

namespace tandem::app {
namespace {

// Issue 12, item 5: a recorded frame plans too. A real stereo cloud of a mug on a table (PCL's
// table_scene_mug_stereo_textured.pcd) is levelled on the table, the mug fitted, and the fixed
// arm plans a collision-free grasp against the frame's world model: no simulator runs. A cloud
// with no plane says so and exits 1.
TEST(Select, CliPlansAGraspOnARealCloudAndRefusesOneWithoutAPlane) {
  const std::string bin = TANDEM_BIN;
  const fs::path pcd =
      fs::path(TANDEM_SHARED_DATA_DIR) / "pcl-organized-rgbd/table_scene_mug_stereo_textured.pcd";
  std::string out;
  const std::string cmd = bin + " select --cloud " + pcd.string() +
                          " --rect 305,220,200,170 --max-grasps 0 --plan --grasp-cache " +
                          GraspCache().string() + " 2>/dev/null";
  ASSERT_EQ(RunShell(cmd, &out), 0) << cmd << "\n" << out.substr(0, 2000);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["model"], "coffee_cup") << "the mug";
  const nlohmann::json& plan = j["plan"];
  ASSERT_EQ(plan["status"], "planned") << plan.dump(1);
  EXPECT_TRUE(plan["robot_pose"]["default"]);
  EXPECT_NEAR(plan["world"]["support_height_m"].get<double>(), 0.60, 0.01) << "levelled table";
  EXPECT_GT(plan["world"]["occupied_voxels"].get<int>(), 100) << "the rest of the frame";
  ASSERT_EQ(plan["stages"].size(), 3u);
  for (const auto& s : plan["stages"]) EXPECT_EQ(s["status"], "planned") << s.dump();
  // The tool ends at the grasp and lifts from it: the path's lowest point is the grasp.
  const auto& grasp_xyz = plan["grasp"]["pose"]["xyz"];
  double nearest = 1e9;
  for (const auto& p : plan["tool_path_m"]) {
    nearest = std::min(nearest, std::hypot(p[0].get<double>() - grasp_xyz[0].get<double>(),
                                           p[1].get<double>() - grasp_xyz[1].get<double>(),
                                           p[2].get<double>() - grasp_xyz[2].get<double>()));
  }
  EXPECT_LT(nearest, 0.005);
  // The grasp is on the fitted mug (within its size of the fit).
  const auto& fit_xyz = j["pose"]["xyz"];
  EXPECT_LT(std::hypot(grasp_xyz[0].get<double>() - fit_xyz[0].get<double>(),
                       grasp_xyz[1].get<double>() - fit_xyz[1].get<double>()),
            0.12);
  // An explicit pose far from the table: the arm cannot reach, said as such (exit 0).
  ASSERT_EQ(RunShell(bin + " select --cloud " + pcd.string() +
                         " --rect 305,220,200,170 --max-grasps 0 --plan --robot-pose -3,0,0,0 "
                         "--grasp-cache " +
                         GraspCache().string() + " 2>/dev/null",
                     &out),
            0);
  EXPECT_EQ(nlohmann::json::parse(out)["plan"]["status"], "unreachable");
  EXPECT_EQ(RunShell(bin + " select --cloud " + pcd.string() +
                         " --rect 305,220,200,170 --plan --robot-pose 1,2 2>/dev/null",
                     &out),
            2);

  // A dome and nothing else: no plane within 1 cm holds 2000 of its points.
  const fs::path dir = tandem::testing::UniqueTempDir("select_plan");
  const fs::path dome = dir / "dome.pcd";
  {
    std::ofstream f(dome);
    const int w = 160, h = 120;
    f << "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << w
      << "\nHEIGHT " << h << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << w * h << "\nDATA ascii\n";
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        // A sphere of 0.5 m radius centred 1.5 m ahead, where each pixel's ray meets it
        // (a pinhole camera, focal length 120 px).
        const Eigen::Vector3d d((u - w / 2.0) / 120.0, (v - h / 2.0) / 120.0, 1.0);
        const Eigen::Vector3d c(0, 0, 1.5);
        const double b = d.dot(c), disc = b * b - d.squaredNorm() * (c.squaredNorm() - 0.25);
        if (disc < 0) {
          f << "nan nan nan 0\n";
          continue;
        }
        const double t = (b - std::sqrt(disc)) / d.squaredNorm();
        const double x = t * d.x(), y = t * d.y(), z = t * d.z();
        f << x << " " << y << " " << z << " 4.2108e+06\n";
      }
    }
  }
  EXPECT_EQ(RunShell(bin + " select --cloud " + dome.string() + " --rect 50,40,60,40 --plan " +
                         "--grasp-cache " + GraspCache().string() + " 2>" + (dir / "err").string(),
                     &out),
            1);
  std::ifstream err(dir / "err");
  const std::string message((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(message.find("no support plane"), std::string::npos) << message;
}

}  // namespace
}  // namespace tandem::app

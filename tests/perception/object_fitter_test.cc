// Model fitting on synthetic points: a model's own surface samples under a known pose, a
// partial (camera-facing) view, and the no_fit and cancel outcomes. The candidate models come
// from grasp::ObjectDatabase (a test may link upward; backend/perception never does).
#include "perception/object_fitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "grasp/object_database.h"
#include "grasp/surface_sampler.h"
#include "scene/object_generator.h"

namespace tandem::perception {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kHousehold = {"red_glass",  "coffee_cup",    "saucer",
                                             "white_bowl", "wine_glass",    "soup_can",
                                             "wood_bowl",  "coffee_creamer"};

// One database for every test: building it samples eight meshes and reads their grasps.
const grasp::ObjectDatabase& Database() {
  static const grasp::ObjectDatabase db = [] {
    grasp::ObjectDatabaseParams p;
    p.grasp_cache_dir = fs::temp_directory_path() / "tandem_object_fitter_test_grasps";
    return grasp::ObjectDatabase::FromEntries(kHousehold, p);
  }();
  return db;
}

// The household models, as FitObject takes them.
const std::vector<PointModel>& Models() { return Database().point_models(); }

// A 640x480 camera 1 m from `target_W`, looking down at 40 degrees, as a head camera does.
FitView ViewOf(const Eigen::Vector3d& target_W) {
  FitView view;
  view.intrinsics = CameraIntrinsics::FromHorizontalFov(640, 480, 1.0);
  const Eigen::Vector3d eye = target_W + Eigen::Vector3d(-0.766, -0.2, 0.643);
  view.X_WC = LookAt(eye, target_W);
  return view;
}

struct Placed {
  Eigen::Isometry3d X_WO;
  std::vector<Eigen::Vector3f> points_W;
};

// Surface samples of a built-in object (another seed than the database's) at a pose on the
// plane z = 0.75; `camera_facing` keeps only samples whose face points at the camera.
Placed Sample(const std::string& name, double x, double y, double yaw, const FitView& view,
              bool camera_facing) {
  const scene::TriMesh mesh = scene::MakeBuiltinObject(name);
  const grasp::SurfaceSamples s = grasp::SampleSurface(mesh, 0.003, /*seed=*/99);
  Placed out;
  out.X_WO = Eigen::Translation3d(x, y, 0.75) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d eye = view.X_WC.translation();
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d p = out.X_WO * s.points[i].cast<double>();
    const Eigen::Vector3d n = out.X_WO.linear() * s.normals[i].cast<double>();
    if (camera_facing && n.dot(eye - p) <= 0) continue;
    out.points_W.push_back(p.cast<float>());
  }
  return out;
}

SupportPlane Table() { return SupportPlane{Eigen::Vector3d::UnitZ(), 0.75}; }

double YawError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d R = a.linear().transpose() * b.linear();
  return std::abs(std::atan2(R(1, 0), R(0, 0)));
}

// The cup's own samples under a known pose (all around, and only its camera-facing side) fit
// back within 3 mm and 3 degrees; the handle fixes the yaw.
TEST(ObjectFitter, OwnSamplesFitBack) {
  for (const bool partial : {false, true}) {
    for (const double yaw : {0.3, 2.0, -2.4}) {
      const FitView view = ViewOf({0.6, 0.1, 0.8});
      const Placed cup = Sample("coffee_cup", 0.6, 0.1, yaw, view, partial);
      const ObjectFit fit = FitObjectToPoints(cup.points_W, view, Table(), Models());
      ASSERT_EQ(fit.status, ObjectFitStatus::kOk) << fit.message;
      EXPECT_EQ(fit.best.model, "coffee_cup") << "partial " << partial << " yaw " << yaw;
      EXPECT_LT((fit.best.X_WO.translation() - cup.X_WO.translation()).norm(), 0.003);
      EXPECT_LT(YawError(fit.best.X_WO, cup.X_WO), 3 * M_PI / 180) << "yaw " << yaw;
      EXPECT_GT(fit.best.fitness, 0.9);
      EXPECT_EQ(fit.scores.size(), kHousehold.size());
    }
  }
}

// Every household model's camera-facing side fits the right model, upright, within the
// issue's 1 cm (bowls land 4-8 mm off: their thin walls leave ICP shallow minima).
TEST(ObjectFitter, PartialViewsPickTheRightModel) {
  for (const auto& name : kHousehold) {
    const FitView view = ViewOf({0.5, -0.2, 0.8});
    const Placed obj = Sample(name, 0.5, -0.2, 0.7, view, /*camera_facing=*/true);
    const ObjectFit fit = FitObjectToPoints(obj.points_W, view, Table(), Models());
    ASSERT_EQ(fit.status, ObjectFitStatus::kOk) << name << ": " << fit.message;
    EXPECT_EQ(fit.best.model, name);
    EXPECT_LT((fit.best.X_WO.translation() - obj.X_WO.translation()).norm(), 0.01) << name;
    EXPECT_LT(std::acos(std::min(1.0, fit.best.X_WO.linear().col(2).z())), 1e-6) << "upright";
    ASSERT_GE(fit.scores.size(), 2u);
    EXPECT_GT(fit.scores[0].fitness, fit.scores[1].fitness) << name;
  }
}

// A snapshot-sized organized cloud: a 40x30 image of one plane 1 m ahead, NaN elsewhere.
Snapshot FlatSnapshot() {
  Snapshot s;
  s.intrinsics = CameraIntrinsics::FromHorizontalFov(40, 30, 1.0);
  s.cloud_C.width = 40;
  s.cloud_C.height = 30;
  s.cloud_C.points.resize(40 * 30);
  for (int v = 10; v < 20; ++v)
    for (int u = 10; u < 20; ++u) {
      const Eigen::Vector3d p = s.intrinsics.Backproject(u, v, 1.0);
      s.cloud_C.at(u, v) = PointXyzRgb{float(p.x()), float(p.y()), float(p.z()), 0, 0, 0};
    }
  return s;
}

TEST(ObjectFitter, EmptyOrTinyMaskIsNoFit) {
  const Snapshot snap = FlatSnapshot();
  Image<uint8_t> mask(40, 30, 1, 0);
  ObjectFit fit = FitObject(snap, mask, Models());
  EXPECT_EQ(fit.status, ObjectFitStatus::kNoFit);
  EXPECT_EQ(fit.mask_points, 0);
  EXPECT_NE(fit.message.find("too few"), std::string::npos) << fit.message;
  for (int v = 12; v < 16; ++v)
    for (int u = 12; u < 16; ++u) mask.at(u, v) = 255;
  fit = FitObject(snap, mask, Models());
  EXPECT_EQ(fit.status, ObjectFitStatus::kNoFit);
  EXPECT_EQ(fit.mask_points, 16);
  // Over pixels without depth the mask has no points at all.
  Image<uint8_t> no_depth(40, 30, 1, 0);
  for (int v = 0; v < 8; ++v)
    for (int u = 0; u < 40; ++u) no_depth.at(u, v) = 255;
  EXPECT_EQ(FitObject(snap, no_depth, Models()).status, ObjectFitStatus::kNoFit);
  EXPECT_THROW(FitObject(snap, Image<uint8_t>(41, 30, 1, 0), Models()), std::invalid_argument);
}

// Points of something that is none of the models (a flat 20 cm plate) are no_fit, a status.
TEST(ObjectFitter, UnknownShapeIsNoFit) {
  const FitView view = ViewOf({0.5, 0.0, 0.8});
  const scene::TriMesh slab = [] {
    scene::TriMesh m = scene::MakeBox(Eigen::Vector3f(0.2f, 0.2f, 0.12f));
    m.Transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, 0.06f)));
    return m;
  }();
  const grasp::SurfaceSamples s = grasp::SampleSurface(slab, 0.003, 5);
  std::vector<Eigen::Vector3f> points;
  const Eigen::Vector3d eye = view.X_WC.translation();
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(0.5, 0, 0.75) + s.points[i].cast<double>();
    if (s.normals[i].cast<double>().dot(eye - p) > 0) points.push_back(p.cast<float>());
  }
  const ObjectFit fit = FitObjectToPoints(points, view, Table(), Models());
  EXPECT_EQ(fit.status, ObjectFitStatus::kNoFit) << fit.best.model << " " << fit.best.fitness;
  EXPECT_LT(fit.best.fitness, ObjectFitParams{}.min_fitness);
}

TEST(ObjectFitter, CancelledTokenStops) {
  const FitView view = ViewOf({0.6, 0.1, 0.8});
  const Placed cup = Sample("coffee_cup", 0.6, 0.1, 0.0, view, true);
  const CancelToken token = CancelToken::Make();
  token.Cancel();
  EXPECT_EQ(FitObjectToPoints(cup.points_W, view, Table(), Models(), {}, token).status,
            ObjectFitStatus::kCancelled);
}

// The models are the caller's plain values: none is a no_fit, a broken one throws naming it.
TEST(ObjectFitter, NoModelsIsNoFitAndABadModelThrows) {
  const FitView view = ViewOf({0.6, 0.1, 0.8});
  const Placed cup = Sample("coffee_cup", 0.6, 0.1, 0.0, view, true);
  const ObjectFit none = FitObjectToPoints(cup.points_W, view, Table(), {});
  EXPECT_EQ(none.status, ObjectFitStatus::kNoFit);
  EXPECT_EQ(none.model_index, -1);
  std::vector<PointModel> models = Models();
  models[1].normals_O.pop_back();
  try {
    FitObjectToPoints(cup.points_W, view, Table(), models);
    FAIL() << "a model with fewer normals than points was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(models[1].name), std::string::npos) << e.what();
  }
}

TEST(ObjectFitter, BadParamsNameTheField) {
  ObjectFitParams p;
  p.inlier_distance_m = 0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inlier_distance_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace tandem::perception

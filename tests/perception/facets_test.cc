// Facet detection (paper 001, section 4) on depth images ray-cast in the test from boxes on a
// table (pinhole camera), and on the labelled real Kinect clouds of shared/data/mosd-tabletop.
#include "perception/facets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "app/wire_facets.h"
#include "perception/internal_facet_steps.h"
#include "sensor/recorded_source.h"

namespace tandem::perception {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

// An axis-aligned box in W standing on the table z = 0.
struct Box {
  Eigen::Vector3d lo, hi;
};

// A ray-cast frame: depth and, per pixel, what it shows: 0 nothing, 1 table, 10 + i the top
// of box i, 20 + i another face of box i.
struct Frame {
  CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, 60 * kDeg);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  DepthImage depth;
  LabelImage truth;
};

// Slab intersection: the entry distance along d (or -1) and whether it enters through the top.
double HitBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, bool* top) {
  double t0 = 0, t1 = 1e9;
  int axis0 = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return -1;
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      axis0 = a;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1;
  }
  *top = axis0 == 2 && d.z() < 0;
  return t0;
}

Frame Render(const std::vector<Box>& boxes, const Eigen::Isometry3d& X_WC, bool table = true) {
  Frame f;
  f.X_WC = X_WC;
  f.depth.Resize(f.k.width, f.k.height, 1, 0.0f);
  f.truth.Resize(f.k.width, f.k.height, 1, 0);
  const Eigen::Vector3d o = X_WC.translation();
  for (int v = 0; v < f.k.height; ++v) {
    for (int u = 0; u < f.k.width; ++u) {
      // d has z_C = 1, so the distance along it is the depth.
      const Eigen::Vector3d d = X_WC.linear() * Eigen::Vector3d((u - f.k.cx_px) / f.k.fx_px,
                                                                (v - f.k.cy_px) / f.k.fy_px, 1);
      double best = 1e9;
      int what = 0;
      if (table && d.z() < 0) {
        best = -o.z() / d.z();
        what = 1;
      }
      for (size_t i = 0; i < boxes.size(); ++i) {
        bool top = false;
        const double t = HitBox(boxes[i], o, d, &top);
        if (t > 0 && t < best) {
          best = t;
          what = static_cast<int>(top ? 10 + i : 20 + i);
        }
      }
      if (what != 0) {
        f.depth.at(u, v) = static_cast<float>(best);
        f.truth.at(u, v) = static_cast<uint16_t>(what);
      }
    }
  }
  return f;
}

// Straight down from `height_m` above `target`, image up along `up`.
Eigen::Isometry3d TopDown(const Eigen::Vector3d& target, double height_m,
                          const Eigen::Vector3d& up = Eigen::Vector3d::UnitY()) {
  return LookAt(target + Eigen::Vector3d(0, 0, height_m), target, up);
}

FacetSet Detect(const Frame& f, FacetImages& images, const FacetParams& params = {},
                const std::optional<SupportSurface>& support = {}) {
  return DetectFacets(f.depth, f.k, f.X_WC, params, images, support);
}

// IoU of facet `id` with the pixels whose truth is `what`.
double IoU(const LabelImage& labels, int id, const LabelImage& truth, int what) {
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    const bool a = labels.data()[i] == id, b = truth.data()[i] == what;
    inter += a && b;
    uni += a || b;
  }
  return uni ? static_cast<double>(inter) / uni : 0.0;
}

// The facet that overlaps the truth `what` most, and its IoU.
std::pair<int, double> BestFacet(const FacetSet& set, const LabelImage& labels,
                                 const LabelImage& truth, int what) {
  std::pair<int, double> best{0, 0.0};
  for (const Facet& f : set.facets) {
    const double iou = IoU(labels, f.id, truth, what);
    if (iou > best.second) best = {f.id, iou};
  }
  return best;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// ---------------------------------------------------------------------------------------
// Depth discontinuities

// A fronto-parallel plane 1 m away whose right half is `step_m` closer.
DepthImage Step(double step_m) {
  DepthImage d(640, 480, 1, 1.0f);
  for (int v = 0; v < 480; ++v)
    for (int u = 320; u < 640; ++u) d.at(u, v) = static_cast<float>(1.0 - step_m);
  return d;
}

TEST(FacetsTest, TwoCentimetreStepIsADiscontinuityOneCentimetreIsNot) {
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, 60 * kDeg);
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  FacetImages images;
  DetectFacets(Step(0.02), k, X_WC, {}, images);
  for (int v = 0; v < 480; ++v) {
    EXPECT_EQ(images.depth_edges.at(319, v), 255) << v;
    EXPECT_EQ(images.depth_edges.at(320, v), 255) << v;
    EXPECT_EQ(images.depth_edges.at(317, v), 0) << v;
    EXPECT_EQ(images.depth_edges.at(322, v), 0) << v;
  }
  // Each side of the 2 cm step is its own facet.
  EXPECT_NE(images.labels.at(100, 240), 0);
  EXPECT_NE(images.labels.at(500, 240), 0);
  EXPECT_NE(images.labels.at(100, 240), images.labels.at(500, 240));

  DetectFacets(Step(0.01), k, X_WC, {}, images);
  size_t edges = 0;
  for (uint8_t e : images.depth_edges.vector()) edges += e != 0;
  EXPECT_EQ(edges, 0u);
  // The threshold is the parameter's: at 5 mm the 1 cm step is a discontinuity.
  FacetParams fine;
  fine.depth_jump_m = 0.005;
  DetectFacets(Step(0.01), k, X_WC, fine, images);
  EXPECT_EQ(images.depth_edges.at(319, 240), 255);
  EXPECT_EQ(images.depth_edges.at(320, 240), 255);
}

TEST(FacetsTest, PixelsWithoutDepthAndTheirNeighboursAreEdges) {
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(64, 48, 60 * kDeg);
  DepthImage d(64, 48, 1, 1.0f);
  d.at(30, 20) = 0.0f;
  FacetImages images;
  FacetParams p;
  p.min_facet_px = 10;
  DetectFacets(d, k, Eigen::Isometry3d::Identity(), p, images);
  for (int v = 19; v <= 21; ++v)
    for (int u = 29; u <= 31; ++u) EXPECT_EQ(images.depth_edges.at(u, v), 255) << u << "," << v;
  EXPECT_EQ(images.depth_edges.at(27, 20), 0);
  EXPECT_EQ(images.labels.at(30, 20), 0);
  // The overlay is the normal image with the edges black.
  EXPECT_EQ(images.overlay.at(30, 21, 2), 0);
  EXPECT_EQ(images.overlay.at(10, 10, 0), images.normals_rgb.at(10, 10, 0));
  EXPECT_GT(images.normals_rgb.at(10, 10, 0), 0);
}

// ---------------------------------------------------------------------------------------
// Facets of constructed scenes

TEST(FacetsTest, TwoBoxesSideBySideGiveTheTableAndOneFacetPerTop) {
  const std::vector<Box> boxes = {{{-0.17, -0.08, 0}, {-0.02, 0.08, 0.06}},
                                  {{0.02, -0.07, 0}, {0.18, 0.07, 0.09}}};
  const Frame f = Render(boxes, TopDown({0, 0, 0}, 0.9));
  FacetImages images;
  const FacetSet set = Detect(f, images);
  int objects = 0, supports = 0;
  for (const Facet& facet : set.facets) (facet.is_support ? supports : objects)++;
  EXPECT_EQ(supports, 1);
  EXPECT_EQ(objects, 2);
  std::set<int> ids;
  for (int i = 0; i < 2; ++i) {
    const auto [id, iou] = BestFacet(set, images.labels, f.truth, 10 + i);
    EXPECT_GT(iou, 0.9) << "box " << i;
    ASSERT_GT(id, 0);
    EXPECT_FALSE(set.facets[id - 1].is_support);
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 2u);
  const auto [table_id, table_iou] = BestFacet(set, images.labels, f.truth, 1);
  EXPECT_GT(table_iou, 0.9);
  EXPECT_TRUE(set.facets[table_id - 1].is_support);
  EXPECT_EQ(table_id, 1);  // largest first
  EXPECT_EQ(set.support.source, "ransac");
  EXPECT_NEAR(std::fabs(set.support.n_W.z()), 1.0, 1e-3);
  EXPECT_NEAR(set.support.Height(Eigen::Vector3d(0.5, 0.5, 0)), 0.0, 2e-3);
  // Labels are 1..N and every facet has at least min_facet_px pixels.
  for (const Facet& facet : set.facets) EXPECT_GE(facet.pixel_count, FacetParams{}.min_facet_px);
}

TEST(FacetsTest, BoxOnAPlaneSeenObliquelyGivesItsTopAndFrontFace) {
  const std::vector<Box> boxes = {{{-0.1, -0.06, 0}, {0.1, 0.06, 0.1}}};
  const Frame f = Render(boxes, LookAt({0, -0.45, 0.9}, {0, 0, 0}));
  FacetImages images;
  const FacetSet set = Detect(f, images);
  const auto [top_id, top_iou] = BestFacet(set, images.labels, f.truth, 10);
  const auto [side_id, side_iou] = BestFacet(set, images.labels, f.truth, 20);
  EXPECT_GT(top_iou, 0.9);
  EXPECT_GT(side_iou, 0.8);
  EXPECT_NE(top_id, side_id);
  ASSERT_GT(top_id, 0);
  ASSERT_GT(side_id, 0);
  int objects = 0;
  for (const Facet& facet : set.facets) objects += !facet.is_support;
  EXPECT_EQ(objects, 2);
  // The front face's normal points at -y, the top's up.
  EXPECT_LT(AngleDeg(set.facets[top_id - 1].normal_W, Eigen::Vector3d::UnitZ()), 3.0);
  EXPECT_LT(AngleDeg(set.facets[side_id - 1].normal_W, -Eigen::Vector3d::UnitY()), 3.0);
  EXPECT_NEAR(set.facets[top_id - 1].top_height_m, 0.1, 0.005);
}

TEST(FacetsTest, BoxTopCogAxesAndExtentsMatchTheConstruction) {
  // 24 x 14 cm top, 8 cm above the table at (0.05, 0.02), image rotated 30 degrees.
  const std::vector<Box> boxes = {{{-0.07, -0.05, 0}, {0.17, 0.09, 0.08}}};
  const Eigen::Vector3d up(std::sin(30 * kDeg), std::cos(30 * kDeg), 0);
  const Frame f = Render(boxes, TopDown({0.05, 0.02, 0}, 0.85, up));
  FacetImages images;
  const FacetSet set = Detect(f, images);
  const auto [id, iou] = BestFacet(set, images.labels, f.truth, 10);
  ASSERT_GT(id, 0);
  EXPECT_GT(iou, 0.9);
  const Facet& top = set.facets[id - 1];
  EXPECT_LT((top.cog_W - Eigen::Vector3d(0.05, 0.02, 0.08)).norm(), 0.005) << top.cog_W.transpose();
  EXPECT_LT(AngleDeg(top.axes_W.col(0).cwiseAbs(), Eigen::Vector3d::UnitX()), 3.0);
  EXPECT_LT(AngleDeg(top.axes_W.col(1).cwiseAbs(), Eigen::Vector3d::UnitY()), 3.0);
  EXPECT_LT(AngleDeg(top.axes_W.col(2), Eigen::Vector3d::UnitZ()), 3.0);  // toward the camera
  EXPECT_NEAR(top.axes_W.determinant(), 1.0, 1e-9);                       // right-handed
  EXPECT_NEAR(top.extent_m.x(), 0.24, 0.01);
  EXPECT_NEAR(top.extent_m.y(), 0.14, 0.01);
  EXPECT_LT(top.extent_m.z(), 0.002);
  EXPECT_NEAR(top.grasp_width_m, 0.14, 0.01);
  EXPECT_NEAR(top.cog_height_m, 0.08, 0.003);
  EXPECT_FALSE(top.is_support);
  EXPECT_EQ(static_cast<int>(top.points_W.size()), top.pixel_count);
  // The pixel statistics agree with the labels.
  EXPECT_GE(top.centroid_px.x(), top.u_min);
  EXPECT_LE(top.centroid_px.x(), top.u_max);
}

TEST(FacetsTest, TableIsTheSupportFacetWithAGivenPlaneToo) {
  const std::vector<Box> boxes = {{{-0.05, -0.04, 0}, {0.05, 0.04, 0.05}}};
  const Frame f = Render(boxes, LookAt({0, -0.3, 0.8}, {0, 0, 0}));
  FacetImages images;
  SupportSurface table;  // z = 0, "table"
  const FacetSet set = Detect(f, images, {}, table);
  EXPECT_EQ(set.support.source, "table");
  const auto [table_id, table_iou] = BestFacet(set, images.labels, f.truth, 1);
  EXPECT_GT(table_iou, 0.9);
  for (const Facet& facet : set.facets) {
    const bool on_table = facet.id == table_id;
    EXPECT_EQ(facet.is_support, on_table) << facet.id;
    if (on_table) {
      EXPECT_LT(std::fabs(facet.cog_height_m), 0.002);
    }
  }
  // A plane 5 cm lower makes the table an object-high surface: no support facet then.
  SupportSurface low;
  low.d = 0.05;
  const FacetSet lowered = Detect(f, images, {}, low);
  for (const Facet& facet : lowered.facets) EXPECT_FALSE(facet.is_support) << facet.id;
  // Nor is a surface 5 cm below the plane (a floor seen beyond the table): it gets no actions.
  SupportSurface high;
  high.d = -0.05;
  FacetSet raised = Detect(f, images, {}, high);
  AssessActions(raised.facets, {});
  const Facet& below = raised.facets[BestFacet(raised, images.labels, f.truth, 1).first - 1];
  EXPECT_FALSE(below.is_support);
  EXPECT_FALSE(below.actions[1].feasible);
  EXPECT_NE(below.actions[1].reason.find(" cm below the support surface"), std::string::npos)
      << below.actions[1].reason;
}

// ---------------------------------------------------------------------------------------
// Actions, support and JSON

TEST(FacetsTest, ActionsSayWhyAWideBoxIsNotGrasped) {
  const std::vector<Box> boxes = {{{-0.2, -0.06, 0}, {0.0, 0.06, 0.08}},    // 12 cm wide
                                  {{0.06, -0.03, 0}, {0.16, 0.03, 0.05}}};  // 6 cm wide
  const Frame f = Render(boxes, TopDown({0, 0, 0}, 0.9));
  FacetImages images;
  FacetSet set = Detect(f, images);
  int checked = 0;
  AssessActions(set.facets, {}, [&](const std::string& kind, const Facet& facet) {
    ++checked;
    // The arm reaches nothing right of x = 0.15 for a pull, say.
    return kind == "pull" && facet.cog_W.x() > 0.05 ? std::string("no IK for the launch pose")
                                                    : std::string();
  });
  const int wide = BestFacet(set, images.labels, f.truth, 10).first;
  const int narrow = BestFacet(set, images.labels, f.truth, 11).first;
  const int table = BestFacet(set, images.labels, f.truth, 1).first;
  ASSERT_TRUE(wide > 0 && narrow > 0 && table > 0);
  const auto& wa = set.facets[wide - 1].actions;
  ASSERT_EQ(wa.size(), 3u);
  EXPECT_EQ(wa[0].kind, "grasp");
  EXPECT_FALSE(wa[0].feasible);
  EXPECT_NE(wa[0].reason.find("wide: the gripper opens 8.5 cm"), std::string::npos) << wa[0].reason;
  EXPECT_EQ(wa[1].kind, "push");
  EXPECT_TRUE(wa[1].feasible) << wa[1].reason;
  EXPECT_TRUE(wa[2].feasible) << wa[2].reason;
  const auto& na = set.facets[narrow - 1].actions;
  EXPECT_TRUE(na[0].feasible) << na[0].reason;
  EXPECT_TRUE(na[1].feasible);
  EXPECT_FALSE(na[2].feasible);
  EXPECT_EQ(na[2].reason, "no IK for the launch pose");
  for (const FacetAction& a : set.facets[table - 1].actions) {
    EXPECT_FALSE(a.feasible);
    EXPECT_NE(a.reason.find("support"), std::string::npos);
  }
  EXPECT_EQ(checked, 5);  // the geometric passes only: wide push, pull; narrow all three

  // A flat piece (5 mm) is neither grasped nor pushed.
  Facet flake = set.facets[narrow - 1];
  flake.top_height_m = 0.005;
  std::vector<Facet> one = {flake};
  AssessActions(one, {});
  EXPECT_FALSE(one[0].actions[0].feasible);
  EXPECT_NE(one[0].actions[0].reason.find("too flat"), std::string::npos);
  EXPECT_FALSE(one[0].actions[1].feasible);
  EXPECT_NE(one[0].actions[1].reason.find("fingertips need 1.0 cm"), std::string::npos);

  const nlohmann::json j = app::FacetSetJson(set);
  ASSERT_EQ(j["facets"].size(), set.facets.size());
  EXPECT_EQ(j["facets"][wide - 1]["id"], wide);
  EXPECT_EQ(j["facets"][wide - 1]["actions"][0]["feasible"], false);
  EXPECT_EQ(j["facets"][wide - 1]["axes"][0].size(), 3u);
  EXPECT_EQ(j["support"]["source"], "ransac");
  EXPECT_GT(j["timings_ms"]["total"].get<double>(), 0.0);
  EXPECT_FALSE(j["facets"][0].contains("points_W"));
}

TEST(FacetsTest, SupportFromThreePointsAndCollinearPoints) {
  const SupportSurface p = SupportFromPoints({0, 0, 0.1}, {1, 0, 0.1}, {0, 1, 0.1}, {0, 0, -1});
  EXPECT_NEAR(p.n_W.z(), -1.0, 1e-12);  // oriented along up_W
  EXPECT_NEAR(p.Height({0.3, 0.4, 0.0}), 0.1, 1e-12);
  EXPECT_EQ(p.source, "operator");
  const SupportSurface q = SupportFromPoints({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1});
  EXPECT_NEAR(q.n_W.z(), 1.0, 1e-12);
  try {
    SupportFromPoints({0, 0, 0}, {0.1, 0, 0}, {0.2, 0.0001, 0}, {0, 0, 1});
    FAIL() << "collinear points accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("support points"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SupportFromPoints({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 1}),
               std::invalid_argument);
}

TEST(FacetsTest, FitSupportPlaneFindsTheTableOrNothing) {
  const std::vector<Box> boxes = {{{-0.05, -0.04, 0}, {0.05, 0.04, 0.05}}};
  const Frame f = Render(boxes, LookAt({0.2, -0.3, 0.8}, {0, 0, 0}));
  OrganizedCloud cloud;
  cloud.width = f.k.width;
  cloud.height = f.k.height;
  cloud.points.resize(static_cast<size_t>(cloud.width) * cloud.height);
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      if (f.depth.at(u, v) <= 0) continue;
      const Eigen::Vector3d p = f.k.Backproject(u, v, f.depth.at(u, v));
      cloud.at(u, v).x = static_cast<float>(p.x());
      cloud.at(u, v).y = static_cast<float>(p.y());
      cloud.at(u, v).z = static_cast<float>(p.z());
    }
  }
  const auto plane = FitSupportPlane(cloud, f.X_WC);
  ASSERT_TRUE(plane);
  EXPECT_EQ(plane->source, "ransac");
  EXPECT_LT(AngleDeg(plane->n_W, Eigen::Vector3d::UnitZ()), 0.5);
  EXPECT_NEAR(plane->d, 0.0, 0.002);
  // The same plane twice (fixed seed).
  const auto again = FitSupportPlane(cloud, f.X_WC);
  EXPECT_EQ(again->n_W, plane->n_W);
  EXPECT_FALSE(FitSupportPlane(cloud, f.X_WC, 0.01, 10'000'000));
}

// ---------------------------------------------------------------------------------------
// Normals

TEST(FacetsTest, BothNormalMethodsAgreeOnATiltedPlane) {
  // A plane through (0, 0, 1) in C with normal tilted 35 degrees about x, toward the camera.
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, 60 * kDeg);
  const Eigen::Vector3d n(0, std::sin(35 * kDeg), -std::cos(35 * kDeg));
  DepthImage d(640, 480, 1, 0.0f);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1);
      d.at(u, v) = static_cast<float>(n.dot(Eigen::Vector3d(0, 0, 1)) / n.dot(ray));
    }
  }
  FacetImages pca, pcl;
  FacetParams p;
  DetectFacets(d, k, Eigen::Isometry3d::Identity(), p, pca);
  p.normal_method = NormalMethod::kPclIntegralImage;
  DetectFacets(d, k, Eigen::Isometry3d::Identity(), p, pcl);
  std::vector<double> to_truth, between;
  for (int v = 20; v < 460; v += 3) {
    for (int u = 20; u < 620; u += 3) {
      const float* a = &pca.scratch.normals_C.at(u, v, 0);
      const float* b = &pcl.scratch.normals_C.at(u, v, 0);
      ASSERT_NE(a[2], 0.0f) << u << "," << v;
      ASSERT_NE(b[2], 0.0f) << u << "," << v;
      const Eigen::Vector3d na(a[0], a[1], a[2]), nb(b[0], b[1], b[2]);
      to_truth.push_back(AngleDeg(na, n));
      between.push_back(AngleDeg(na, nb));
    }
  }
  std::sort(to_truth.begin(), to_truth.end());
  std::sort(between.begin(), between.end());
  EXPECT_LT(to_truth.back(), 0.5);
  EXPECT_LT(between[between.size() / 2], 1.0);
  EXPECT_LT(between[between.size() * 95 / 100], 3.0);
  // normals_rgb is 255 (n + 1) / 2.
  const float* a = &pca.scratch.normals_C.at(320, 240, 0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pca.normals_rgb.at(320, 240, c), 127.5 * (a[c] + 1), 1.0);
  // One facet covers the plane with either method.
  EXPECT_EQ(pca.labels.at(320, 240), 1);
  EXPECT_EQ(pcl.labels.at(320, 240), 1);
}

TEST(FacetsTest, PcaNormalsDoNotBleedOverADiscontinuity) {
  // The window of a pixel next to the 5 cm step leaves out the points beyond it.
  FacetImages images;
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, 60 * kDeg);
  internal::ComputePoints(Step(0.05), k, images.scratch);
  internal::ComputePcaNormals(3, 0.02, images.scratch);
  for (int u = 310; u < 330; ++u) {
    const float* n = &images.scratch.normals_C.at(u, 240, 0);
    EXPECT_LT(std::fabs(n[0]), 1e-4) << u;
    EXPECT_NEAR(n[2], -1.0, 1e-6) << u;
  }
}

// ---------------------------------------------------------------------------------------
// Inputs

TEST(FacetsTest, BadParametersAndSizesNameTheField) {
  FacetParams p;
  p.depth_jump_m = 0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth_jump_m"), std::string::npos);
  }
  p = {};
  p.mean_shift_downscale = 3;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.max_facets = 70000;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  FacetImages images;
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, 1.0);
  try {
    DetectFacets(DepthImage(320, 240, 1, 1.0f), k, Eigen::Isometry3d::Identity(), {}, images);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth_m"), std::string::npos);
  }
}

TEST(FacetsTest, ReusedImagesGiveTheSameFacetsAndCancelGivesNone) {
  const std::vector<Box> boxes = {{{-0.05, -0.04, 0}, {0.05, 0.04, 0.05}}};
  const Frame f = Render(boxes, LookAt({0, -0.3, 0.8}, {0, 0, 0}));
  FacetImages images;
  const FacetSet a = Detect(f, images);
  const LabelImage first = images.labels;
  const uint16_t* buffer = images.labels.data();
  const FacetSet b = Detect(f, images);
  EXPECT_EQ(images.labels.vector(), first.vector());
  EXPECT_EQ(images.labels.data(), buffer);  // reused, not reallocated
  ASSERT_EQ(a.facets.size(), b.facets.size());
  for (size_t i = 0; i < a.facets.size(); ++i) EXPECT_EQ(a.facets[i].cog_W, b.facets[i].cog_W);
  const CancelToken cancel = CancelToken::Make();
  cancel.Cancel();
  const FacetSet c = DetectFacets(f.depth, f.k, f.X_WC, {}, images, std::nullopt, {}, cancel);
  EXPECT_TRUE(c.facets.empty());
}

// Real clouds (every labelled mOSD object covered by a pure facet, and the README's coverage
// figures): tests/perception/facet_figures_test.cc.

}  // namespace
}  // namespace tandem::perception

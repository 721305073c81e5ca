#include "grasp/grasp_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "grasp/surface_sampler.h"
#include "scene/object_generator.h"

namespace tandem::grasp {
namespace {

const std::vector<std::string> kFig4 = {"red_glass",  "coffee_cup", "saucer",    "white_bowl",
                                        "wine_glass", "soup_can",   "wood_bowl", "coffee_creamer"};

/** Independent check of one grasp against a denser, differently seeded sampling. */
void ExpectPhysical(const GraspCandidate& g, const SurfaceSamples& s, const GripperParams& gp,
                    const std::string& what) {
  const Eigen::Isometry3d X_GO = g.X_OG.inverse();
  const double half_w = g.width_m / 2, half_open = g.pregrasp_opening_m / 2;
  const double x_lo = gp.tip_offset_m - gp.finger_depth_m, x_hi = gp.tip_offset_m;
  double left = 1e9, right = 1e9;  // distance of the nearest sample to each closed pad
  int inside_open_fingers = 0;
  for (const auto& p_O : s.points) {
    const Eigen::Vector3d p = X_GO * p_O.cast<double>();
    if (p.x() < x_lo || p.x() > x_hi || std::abs(p.z()) > gp.finger_width_m / 2) continue;
    left = std::min(left, std::abs(p.y() - half_w));
    right = std::min(right, std::abs(p.y() + half_w));
    // Strictly inside a pre-shaped finger (1 mm margin for the sampling).
    const double ay = std::abs(p.y());
    if (ay > half_open + 1e-3 && ay < half_open + gp.finger_thickness_m - 1e-3) {
      ++inside_open_fingers;
    }
  }
  EXPECT_LT(left, 2e-3) << what << ": +y pad touches nothing";
  EXPECT_LT(right, 2e-3) << what << ": -y pad touches nothing";
  EXPECT_EQ(inside_open_fingers, 0) << what;
}

TEST(GenerateGrasps, EveryFig4ObjectHasPhysicalGraspsWithinTheGripper) {
  const GraspParams params;
  for (const std::string& name : kFig4) {
    SCOPED_TRACE(name);
    const scene::TriMesh mesh = scene::MakeBuiltinObject(name);
    const std::vector<GraspCandidate> grasps = GenerateGrasps(mesh, params);
    ASSERT_GE(grasps.size(), 3u);
    const SurfaceSamples dense = SampleSurface(mesh, 0.001, 99);
    std::map<std::string, int> kinds;
    for (size_t i = 0; i < grasps.size(); ++i) {
      const GraspCandidate& g = grasps[i];
      ++kinds[g.kind];
      EXPECT_GT(g.width_m, 0.0);
      EXPECT_LE(g.width_m, params.gripper.max_opening_m - 2 * params.search.min_clearance_m);
      EXPECT_LE(g.pregrasp_opening_m, params.gripper.max_opening_m + 1e-12);
      EXPECT_GE(g.pregrasp_opening_m, g.width_m);
      EXPECT_GE(g.score, 0.0);
      EXPECT_LE(g.score, 1.0);
      if (i > 0) {
        EXPECT_LE(g.score, grasps[i - 1].score);
      }
      EXPECT_NEAR(
          (g.X_OG.linear().transpose() * g.X_OG.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0,
          1e-9);
      EXPECT_NEAR(g.X_OG.linear().determinant(), 1.0, 1e-9);
      if (g.kind == "side") {
        EXPECT_NEAR(g.approach_O().z(), 0.0, 1e-9);
      }
      if (g.kind == "top") {
        EXPECT_NEAR(g.approach_O().z(), -1.0, 1e-9);
      }
      if (g.kind == "rim") {
        EXPECT_LT(g.approach_O().z(), -0.3);  // from above
      }
      if (g.kind == "edge") {
        EXPECT_LT(g.approach_O().z(), 0.0);  // from outside, tilted down onto the lip
        EXPECT_NEAR(g.approach_O().dot(g.closing_O()), 0.0, 1e-9);
      }
      EXPECT_TRUE(g.kind == "side" || g.kind == "top" || g.kind == "rim" || g.kind == "edge")
          << g.kind;
      ExpectPhysical(g, dense, params.gripper, name + " grasp " + std::to_string(i));
    }
    std::string summary;
    for (const auto& [k, n] : kinds) summary += k + "=" + std::to_string(n) + " ";
    std::cout << name << ": " << grasps.size() << " grasps (" << summary << "), best "
              << grasps[0].kind << " width " << grasps[0].width_m * 1000 << " mm score "
              << grasps[0].score << "\n";
  }
}

TEST(GenerateGrasps, ShapePrimitivesMatchTheObjects) {
  auto kinds_of = [](const std::string& name) {
    std::map<std::string, int> kinds;
    for (const auto& g : GenerateGrasps(scene::MakeBuiltinObject(name))) ++kinds[g.kind];
    return kinds;
  };
  // Bowls are too wide for the hand: only their rims can be pinched.
  for (const char* bowl : {"white_bowl", "wood_bowl"}) {
    auto k = kinds_of(bowl);
    EXPECT_GT(k["rim"], 0) << bowl;
    EXPECT_EQ(k["side"], 0) << bowl;
    EXPECT_EQ(k["top"], 0) << bowl;
  }
  // A can is closed on top and narrow: side and top grasps, no rim.
  auto can = kinds_of("soup_can");
  EXPECT_GT(can["side"], 0);
  EXPECT_GT(can["top"], 0);
  EXPECT_EQ(can["rim"], 0);
  // A saucer is wide and flat: only its outer lip can be pinched.
  auto saucer = kinds_of("saucer");
  EXPECT_GT(saucer["edge"], 0);
  EXPECT_EQ(saucer["side"], 0);
  EXPECT_EQ(saucer["top"], 0);
  EXPECT_EQ(can["edge"], 0);  // narrow enough to close across
  // A cup: around the body and on its rim.
  auto cup = kinds_of("coffee_cup");
  EXPECT_GT(cup["side"], 0);
  EXPECT_GT(cup["rim"], 0);
}

TEST(GenerateGrasps, SideGraspOfACylinderClosesOnItsDiameter) {
  // A 60 mm cylinder standing on z = 0: every side grasp's width is the diameter.
  scene::TriMesh cyl = scene::MakeCylinder(0.03f, 0.1f, 48);
  cyl.Transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, 0.05f)));
  int sides = 0;
  for (const auto& g : GenerateGrasps(cyl)) {
    if (g.kind != "side") continue;
    ++sides;
    EXPECT_NEAR(g.width_m, 0.06, 1.5e-3);
    // Centred on the axis: the closing line passes through it.
    const Eigen::Vector3d o = g.X_OG.translation(), y = g.closing_O();
    const Eigen::Vector3d off = o - o.dot(y) * y;
    EXPECT_NEAR(off.head<2>().norm(), 0.0, 0.05);  // within the pad's depth along x
    EXPECT_NEAR(std::abs(o.dot(y)), 0.0, 1.5e-3);
  }
  EXPECT_GT(sides, 0);
}

TEST(GenerateGrasps, TooWideObjectHasNoGrasps) {
  // A 20 cm closed cylinder: wider than the 9 cm hand from every side, closed on top.
  scene::TriMesh drum = scene::MakeCylinder(0.1f, 0.2f);
  drum.Transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, 0.1f)));
  EXPECT_TRUE(GenerateGrasps(drum).empty());
}

TEST(GenerateGrasps, RejectsBadParams) {
  GraspParams p;
  p.gripper.max_opening_m = 0;
  EXPECT_THROW(GenerateGrasps(scene::MakeBuiltinObject("soup_can"), p), std::invalid_argument);
  p = GraspParams{};
  p.search.side_yaws = 0;
  EXPECT_THROW(GenerateGrasps(scene::MakeBuiltinObject("soup_can"), p), std::invalid_argument);
  p = GraspParams{};
  p.search.edge_tilts_deg = {30.0, 90.0};
  EXPECT_THROW(GenerateGrasps(scene::MakeBuiltinObject("saucer"), p), std::invalid_argument);
  p = GraspParams{};
  p.search.edge_clearance_m = -0.001;
  EXPECT_THROW(GenerateGrasps(scene::MakeBuiltinObject("saucer"), p), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::grasp

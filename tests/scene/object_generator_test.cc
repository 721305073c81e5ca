// Built-in household objects: real-world sizes, lean meshes, outward normals.
#include "scene/object_generator.h"

#include <gtest/gtest.h>

#include "mesh_checks.h"

namespace tandem::scene {
namespace {

struct Expected {
  const char* name;
  Eigen::Vector3f size_m;  // x, y, z of the bounding box
  bool closed;             // a closed, outward surface (the handle's tube ends are open)
};

// Real-world sizes: paper 000 Fig. 4 objects and paper 002's row objects (common retail sizes).
const Expected kExpected[] = {
    {"red_glass", {0.080f, 0.080f, 0.120f}, true},
    {"coffee_cup", {0.108f, 0.082f, 0.095f}, false},  // 8.2 cm cup + handle
    {"saucer", {0.150f, 0.150f, 0.018f}, true},
    {"white_bowl", {0.150f, 0.150f, 0.065f}, true},
    {"wine_glass", {0.084f, 0.084f, 0.205f}, true},
    {"soup_can", {0.066f, 0.066f, 0.101f}, true},
    {"wood_bowl", {0.200f, 0.200f, 0.080f}, true},
    {"coffee_creamer", {0.070f, 0.070f, 0.120f}, true},
    {"cereal_box", {0.070f, 0.190f, 0.280f}, true},
    {"juice_box", {0.040f, 0.063f, 0.105f}, true},
    {"water_bottle", {0.065f, 0.065f, 0.210f}, true},
    {"wine_bottle", {0.074f, 0.074f, 0.300f}, true},
    {"milk_carton", {0.070f, 0.070f, 0.245f}, false},  // fin sits on the roof
};

TEST(ObjectGeneratorTest, EveryObjectHasItsRealWorldSize) {
  ASSERT_EQ(BuiltinObjectNames().size(), std::size(kExpected));
  for (const Expected& e : kExpected) {
    SCOPED_TRACE(e.name);
    const TriMesh m = MakeBuiltinObject(e.name);
    const Eigen::AlignedBox3f b = m.Bounds();
    // Size within 3 mm of the real object's (the polygon's flats make round ones ~0.5% small).
    EXPECT_LT((b.sizes() - e.size_m).cwiseAbs().maxCoeff(), 0.003f) << b.sizes().transpose();
    EXPECT_NEAR(b.min().z(), 0.0f, 1e-6f);  // stands on its frame's origin
    EXPECT_LT(std::abs(b.center().y()), 0.002f);
    EXPECT_LE(m.triangle_count(), 3000u);
    EXPECT_GT(testing::SignedVolume(m), 0.0);
    EXPECT_GT(testing::NormalAgreement(m), 0.99);
    if (e.closed) {
      EXPECT_TRUE(testing::IsClosed(m));
    }
    const BuiltinLook look = BuiltinObjectLook(e.name);
    EXPECT_GT(look.mass_kg, 0.05);
    EXPECT_LT(look.mass_kg, 1.5);
  }
}

TEST(ObjectGeneratorTest, GlassesAreOpenVesselsAndTranslucent) {
  for (const char* name : {"red_glass", "wine_glass"}) {
    const TriMesh m = MakeBuiltinObject(name);
    const float top = m.Bounds().max().z();
    // Some vertices near the axis well below the rim: the inside bottom of the cavity.
    bool cavity = false;
    for (const auto& p : m.positions)
      cavity |= std::hypot(p.x(), p.y()) < 1e-4f && p.z() > 0.005f && p.z() < top - 0.05f;
    EXPECT_TRUE(cavity) << name;
    EXPECT_TRUE(BuiltinObjectLook(name).translucent) << name;
    EXPECT_LT(BuiltinObjectLook(name).a, 0.6f) << name;
  }
  EXPECT_FALSE(BuiltinObjectLook("soup_can").translucent);
}

TEST(ObjectGeneratorTest, SoupCanLabelWrapsAround) {
  const TriMesh can = MakeBuiltinObject("soup_can");
  ASSERT_NE(can.texture, nullptr);
  ASSERT_EQ(can.uvs.size(), can.positions.size());
  float u_min = 1, u_max = 0;
  for (const auto& uv : can.uvs) {
    u_min = std::min(u_min, uv.x());
    u_max = std::max(u_max, uv.x());
  }
  EXPECT_FLOAT_EQ(u_min, 0.0f);
  EXPECT_FLOAT_EQ(u_max, 1.0f);
}

TEST(ObjectGeneratorTest, DeterministicAndUnknownNamesListTheKnownOnes) {
  const TriMesh a = MakeBuiltinObject("coffee_cup"), b = MakeBuiltinObject("coffee_cup");
  EXPECT_EQ(a.positions, b.positions);
  try {
    MakeBuiltinObject("teapot");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wine_glass"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BuiltinObjectLook("teapot"), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::scene

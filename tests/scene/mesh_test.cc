// Primitive and lathe meshes: sizes, outward normals, closed caps.
#include "scene/mesh.h"

#include <gtest/gtest.h>

#include "mesh_checks.h"

namespace tandem::scene {
namespace {

using testing::IsClosed;
using testing::NormalAgreement;
using testing::SignedVolume;

TEST(MeshTest, BoxHasItsSizeVolumeAndOutwardNormals) {
  const TriMesh box = MakeBox({0.2f, 0.4f, 0.6f});
  box.Validate("box");
  EXPECT_EQ(box.triangle_count(), 12u);
  const Eigen::AlignedBox3f b = box.Bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(-0.1f, -0.2f, -0.3f)));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f)));
  EXPECT_NEAR(SignedVolume(box), 0.2 * 0.4 * 0.6, 1e-7);
  EXPECT_EQ(NormalAgreement(box), 1.0);
  EXPECT_TRUE(IsClosed(box));
}

TEST(MeshTest, CylinderIsClosedAlongZ) {
  const TriMesh c = MakeCylinder(0.05f, 0.3f, 48);
  c.Validate("cylinder");
  const Eigen::AlignedBox3f b = c.Bounds();
  EXPECT_NEAR(b.min().z(), -0.15f, 1e-6f);
  EXPECT_NEAR(b.max().z(), 0.15f, 1e-6f);
  EXPECT_NEAR(b.max().x(), 0.05f, 1e-6f);
  // A 48-gon has (48 / 2pi) sin(2pi / 48) = 0.99715 of the circle's area.
  EXPECT_NEAR(SignedVolume(c) / (M_PI * 0.05 * 0.05 * 0.3), 0.99715, 1e-4);
  EXPECT_EQ(NormalAgreement(c), 1.0);
  EXPECT_TRUE(IsClosed(c));
}

TEST(MeshTest, SphereNormalsAreRadial) {
  const TriMesh s = MakeSphere(0.1f, 24, 16);
  EXPECT_NEAR(s.Bounds().max().z(), 0.1f, 1e-6f);
  EXPECT_NEAR(SignedVolume(s) / (4.0 / 3 * M_PI * 1e-3), 1.0, 0.03);
  EXPECT_TRUE(IsClosed(s));
  for (size_t i = 0; i < s.positions.size(); ++i) {
    EXPECT_NEAR(s.normals[i].dot(s.positions[i].normalized()), 1.0f, 1e-5f);
  }
}

TEST(MeshTest, OpenLatheProfileOfACupHasAnInsideAndOutside) {
  // A tumbler: outer wall up, lip, inner wall down to the inner bottom center.
  const TriMesh cup = MakeLathe(
      {{0, 0}, {0.04f, 0}, {0.04f, 0.1f}, {0.036f, 0.1f}, {0.036f, 0.01f}, {0, 0.01f}}, 32);
  EXPECT_TRUE(IsClosed(cup));
  EXPECT_EQ(NormalAgreement(cup), 1.0);
  const double polygon = 32 / (2 * M_PI) * std::sin(2 * M_PI / 32);
  const double solid = M_PI * (0.04 * 0.04 * 0.1 - 0.036 * 0.036 * 0.09) * polygon;
  EXPECT_NEAR(SignedVolume(cup), solid, 1e-9);
  // The inner wall's band (33 vertex pairs) has normals pointing at the axis, into the
  // cavity; no vertex on that radius points outwards.
  int inward = 0, outward = 0;
  for (size_t i = 0; i < cup.positions.size(); ++i) {
    const Eigen::Vector3f& p = cup.positions[i];
    if (std::abs(std::hypot(p.x(), p.y()) - 0.036f) > 1e-5f) continue;
    const float radial = cup.normals[i].dot(Eigen::Vector3f(p.x(), p.y(), 0).normalized());
    inward += radial < -0.999f;
    outward += radial > 0.001f;
  }
  EXPECT_EQ(inward, 2 * 33);
  EXPECT_EQ(outward, 0);
}

TEST(MeshTest, TransformScalesAndFlipsWindingForMirrors) {
  TriMesh box = MakeBox({1, 1, 1});
  box.Transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, 1)), {2, 1, -1});
  EXPECT_NEAR(SignedVolume(box), 2.0, 1e-6);  // winding flipped back to outwards
  EXPECT_EQ(NormalAgreement(box), 1.0);
  EXPECT_NEAR(box.Bounds().max().z(), 1.5f, 1e-6f);
}

TEST(MeshTest, LatheRejectsShortProfiles) {
  EXPECT_THROW(MakeLathe({{0, 0}}), std::invalid_argument);
  EXPECT_THROW(MakeLathe({{0, 0}, {1, 0}}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::scene

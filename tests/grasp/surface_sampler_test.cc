#include "grasp/surface_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tandem::grasp {
namespace {

TEST(SurfaceSampler, BoxAreaCountAndPointsOnTheFaces) {
  const scene::TriMesh box = scene::MakeBox(Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  const SurfaceSamples s = SampleSurface(box, 0.01, 7);
  const double area = 2 * (0.1 * 0.2 + 0.1 * 0.3 + 0.2 * 0.3);
  EXPECT_NEAR(s.area_m2, area, 1e-6);
  EXPECT_EQ(s.points.size(), static_cast<size_t>(std::ceil(area / 1e-4)));
  int on_top = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3f d = s.points[i].cwiseAbs() - Eigen::Vector3f(0.05f, 0.1f, 0.15f);
    // On the surface: inside the box and on (within 1 um of) at least one face plane.
    EXPECT_LE(d.maxCoeff(), 1e-6f);
    EXPECT_GE(d.maxCoeff(), -1e-6f);
    EXPECT_NEAR(s.normals[i].norm(), 1.0f, 1e-5f);
    // The normal is the outward normal of the face the point lies on.
    EXPECT_GT(s.normals[i].dot(s.points[i]), 0.0f);
    on_top += s.points[i].z() > 0.15f - 1e-6f ? 1 : 0;
  }
  // Uniform by area: the top face holds 0.02 / 0.22 of the samples (3 sigma tolerance).
  const double expect = s.points.size() * 0.02 / area;
  EXPECT_NEAR(on_top, expect, 3 * std::sqrt(expect));
}

TEST(SurfaceSampler, DeterministicPerSeed) {
  const scene::TriMesh m = scene::MakeCylinder(0.03f, 0.1f);
  const SurfaceSamples a = SampleSurface(m, 0.005, 3), b = SampleSurface(m, 0.005, 3);
  const SurfaceSamples c = SampleSurface(m, 0.005, 4);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  EXPECT_NE(a.points[0], c.points[0]);
}

TEST(SurfaceSampler, RejectsBadSpacingAndEmptyMesh) {
  const scene::TriMesh m = scene::MakeCylinder(0.03f, 0.1f);
  EXPECT_THROW(SampleSurface(m, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(SampleSurface(m, 1e-6, 1), std::invalid_argument);  // too many samples
  EXPECT_THROW(SampleSurface(scene::TriMesh{}, 0.01, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::grasp

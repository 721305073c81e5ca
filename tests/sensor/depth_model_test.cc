#include "sensor/depth_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

namespace tandem::sensor {
namespace {

constexpr int kW = 640, kH = 480;

DepthImage Plane(float z_m) { return DepthImage(kW, kH, 1, z_m); }

// A box face at 1 m (columns [300, 400), rows [200, 300)) in front of a wall at 2 m.
DepthImage BoxOnWall() {
  DepthImage d = Plane(2.0f);
  for (int v = 200; v < 300; ++v) {
    for (int u = 300; u < 400; ++u) {
      d.at(u, v) = 1.0f;
    }
  }
  return d;
}

struct Stats {
  double mean = 0, sd = 0;
  size_t n = 0;
};

Stats ErrorStats(const DepthImage& measured, float truth) {
  Stats s;
  double sum = 0, sum_sq = 0;
  for (size_t i = 0; i < measured.size(); ++i) {
    const float z = measured.data()[i];
    if (z <= 0) {
      continue;
    }
    const double e = z - truth;
    sum += e, sum_sq += e * e, ++s.n;
  }
  s.mean = sum / s.n;
  s.sd = std::sqrt(sum_sq / s.n - s.mean * s.mean);
  return s;
}

double ValidFraction(const DepthImage& d, int u0, int u1, int v0, int v1) {
  int valid = 0, all = 0;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      valid += d.at(u, v) > 0 ? 1 : 0, ++all;
    }
  }
  return static_cast<double>(valid) / all;
}

TEST(DepthModel, DisabledIsPerfectSensor) {
  DepthNoiseParams p;
  p.enabled = false;
  DepthImage d = BoxOnWall();
  d.at(5, 5) = 0.2f;  // even out-of-range values stay: a perfect sensor changes nothing
  const DepthImage before = d;
  ApplyDepthModel(p, LabelImage(), {}, 7, d);
  EXPECT_EQ(d.vector(), before.vector());
}

// The noisy sensor's depth error on a flat wall matches DepthErrorModel: std within 10%,
// mean bias under 5% of a sigma (n ~ 3e5, so sampling error is ~0.2% of a sigma).
TEST(DepthModel, NoiseStatisticsMatchModel) {
  const DepthNoiseParams p;
  for (float z : {1.0f, 2.0f, 3.0f}) {
    DepthImage d = Plane(z);
    ApplyDepthModel(p, LabelImage(), {}, 42, d);
    const Stats s = ErrorStats(d, z);
    const DepthErrorAt model = DepthErrorModel(p, z);
    SCOPED_TRACE("z = " + std::to_string(z));
    EXPECT_GT(s.n, 0.99 * kW * kH);
    EXPECT_NEAR(s.sd, model.total_sigma_m, 0.10 * model.total_sigma_m);
    EXPECT_LT(std::abs(s.mean), 0.05 * model.total_sigma_m);
    // The figures themselves: sigma = k z^2, step = q z^2 / (f b).
    EXPECT_NEAR(model.noise_sigma_m, 1.5e-3 * z * z, 1e-12);
    EXPECT_NEAR(model.quant_step_m, 0.125 * z * z / (580.0 * 0.075), 1e-12);
  }
}

TEST(DepthModel, NoiseAloneIsKZSquared) {
  DepthNoiseParams p;
  p.disparity_step_px = 0;
  for (float z : {1.0f, 3.0f}) {
    DepthImage d = Plane(z);
    ApplyDepthModel(p, LabelImage(), {}, 3, d);
    const double sigma = p.axial_noise_k_per_m * z * z;
    EXPECT_NEAR(ErrorStats(d, z).sd, sigma, 0.03 * sigma) << "z = " << z;
  }
}

// Every reading lies on a disparity level (d = f b / z a multiple of 1/8 px), and adjacent
// observed levels are one model step apart.
TEST(DepthModel, QuantisationStepObserved) {
  const DepthNoiseParams p;
  const double fb = p.native_focal_px * p.baseline_m;
  for (float z : {1.0f, 2.0f, 3.0f}) {
    DepthImage d = Plane(z);
    ApplyDepthModel(p, LabelImage(), {}, 11, d);
    std::set<float> levels;
    for (size_t i = 0; i < d.size(); ++i) {
      if (d.data()[i] <= 0) {
        continue;
      }
      const double k = fb / d.data()[i] / p.disparity_step_px;
      ASSERT_NEAR(k, std::round(k), 1e-3) << "reading " << d.data()[i] << " is off the grid";
      levels.insert(d.data()[i]);
    }
    ASSERT_GE(levels.size(), 3u);
    // The two levels nearest the truth: their gap is the model's step at z (within 2%).
    auto above = levels.lower_bound(z);
    ASSERT_NE(above, levels.begin());
    ASSERT_NE(above, levels.end());
    const double gap = *above - *std::prev(above);
    const double step = DepthErrorModel(p, z).quant_step_m;
    EXPECT_NEAR(gap, step, 0.02 * step) << "z = " << z;
  }
}

TEST(DepthModel, RangeWindow) {
  const DepthNoiseParams p;
  for (float z : {0.3f, 5.5f}) {
    DepthImage d = Plane(z);
    ApplyDepthModel(p, LabelImage(), {}, 1, d);
    EXPECT_EQ(ValidFraction(d, 0, kW, 0, kH), 0.0) << "z = " << z;
  }
}

TEST(DepthModel, TranslucentKeepsFewNoisyReadings) {
  DepthNoiseParams p;
  DepthImage d = Plane(1.5f);
  LabelImage labels(kW, kH, 1, 1);
  for (int v = 0; v < kH; ++v) {
    for (int u = kW / 2; u < kW; ++u) {
      labels.at(u, v) = 2;  // right half: glass
    }
  }
  ApplyDepthModel(p, labels, {false, false, true}, 5, d);
  const double glass = ValidFraction(d, kW / 2, kW, 0, kH);
  const double opaque = ValidFraction(d, 0, kW / 2, 0, kH);
  // n = 153600: the binomial sd of the fraction is 5.6e-4.
  EXPECT_NEAR(glass, p.translucent_keep_fraction * (1 - p.random_dropout_prob), 0.004);
  EXPECT_GT(opaque, 0.99);
  DepthImage glass_only(kW / 2, kH, 1);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW / 2; ++u) {
      glass_only.at(u, v) = d.at(u + kW / 2, v);
    }
  }
  const double model =
      std::hypot(DepthErrorModel(p, 1.5).total_sigma_m, p.translucent_noise_sigma_m);
  EXPECT_NEAR(ErrorStats(glass_only, 1.5f).sd, model, 0.15 * model);
}

// A box at 1 m before a wall at 2 m: the projector (at +x) casts a shadow band of width
// f b (1/z_near - 1/z_far) = 43.5 - 21.75 = 21.75 px on the wall left of the box, and
// pixels along the box's outline drop with edge_dropout_prob.
TEST(DepthModel, ShadowBandAndEdgeDropoutAtDepthStep) {
  const DepthNoiseParams p;
  DepthImage d = BoxOnWall();
  ApplyDepthModel(p, LabelImage(), {}, 9, d);
  // The shadow (deterministic): columns 279..299 satisfy u - 21.75 > 256.5 + 0.5.
  for (int v = 205; v < 295; ++v) {
    for (int u = 279; u < 300; ++u) {
      ASSERT_EQ(d.at(u, v), 0.0f) << "u " << u << " v " << v;
    }
  }
  EXPECT_GT(ValidFraction(d, 240, 277, 205, 295), 0.97);  // left of the band the wall is lit
  // No shadow on the right side, beyond the edge band.
  EXPECT_GT(ValidFraction(d, 402, 430, 205, 295), 0.97);
  // Edge pixels (the box's left and right columns, the wall's column right of it).
  for (int u : {300, 399, 400}) {
    EXPECT_NEAR(ValidFraction(d, u, u + 1, 205, 295), 1 - p.edge_dropout_prob, 0.17) << "u " << u;
  }
  EXPECT_GT(ValidFraction(d, 305, 395, 205, 295), 0.97);  // box interior
}

TEST(DepthModel, ShadowSideFollowsProjector) {
  DepthNoiseParams p;
  p.projector_side = -1;
  DepthImage d = BoxOnWall();
  ApplyDepthModel(p, LabelImage(), {}, 9, d);
  EXPECT_EQ(ValidFraction(d, 400, 421, 205, 295), 0.0);  // mirrored: band on the right
  EXPECT_GT(ValidFraction(d, 270, 298, 205, 295), 0.97);
}

// A surface whose depth grows 2.5 cm per row (under edge_jump_m, so not an edge) is seen at
// 82..86 degrees incidence in rows 5..40 (tan = 0.025 f / z with z = 1.1..2 m).
TEST(DepthModel, GrazingSurfaceDrops) {
  DepthNoiseParams p;
  p.random_dropout_prob = 0;
  auto slope = [] {
    DepthImage d(kW, kH, 1);
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) {
        d.at(u, v) = 1.0f + 0.025f * v;
      }
    }
    return d;
  };
  DepthImage d = slope();
  ApplyDepthModel(p, LabelImage(), {}, 2, d);
  EXPECT_LT(ValidFraction(d, 0, kW, 5, 40), 0.85);
  p.grazing_start_deg = 90;  // disabled
  DepthImage d2 = slope();
  ApplyDepthModel(p, LabelImage(), {}, 2, d2);
  EXPECT_GT(ValidFraction(d2, 0, kW, 5, 40), 0.99);
}

TEST(DepthModel, DeterministicForSeed) {
  const DepthNoiseParams p;
  DepthImage a = BoxOnWall(), b = BoxOnWall(), c = BoxOnWall();
  ApplyDepthModel(p, LabelImage(), {}, 123, a);
  ApplyDepthModel(p, LabelImage(), {}, 123, b);
  ApplyDepthModel(p, LabelImage(), {}, 124, c);
  EXPECT_EQ(a.vector(), b.vector());
  EXPECT_NE(a.vector(), c.vector());
}

TEST(DepthModel, BadInputsNameTheField) {
  DepthNoiseParams p;
  p.edge_dropout_prob = 1.5;
  DepthImage d = Plane(1.0f);
  try {
    ApplyDepthModel(p, LabelImage(), {}, 1, d);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("edge_dropout_prob = 1.5"), std::string::npos) << e.what();
  }
  try {
    ApplyDepthModel(DepthNoiseParams{}, LabelImage(32, 24, 1), {}, 1, d);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("labels are 32x24"), std::string::npos) << e.what();
  }
}

TEST(DepthModel, RunsAt640x480AndNoisesTheReadings) {
  const DepthNoiseParams p;
  const DepthImage scene = BoxOnWall();
  LabelImage labels(kW, kH, 1, 1);
  DepthImage d;
  double best_ms = 1e9;
  for (int i = 0; i < 10; ++i) {
    d = scene;
    const auto t0 = std::chrono::steady_clock::now();
    ApplyDepthModel(p, labels, {false, false}, i, d);
    const auto t1 = std::chrono::steady_clock::now();
    best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  // Printed, not asserted (issue 10: no wall-clock bounds in tests); the target (< 5 ms) is
  // shown by tests/bench/workstation_bench, whose snapshot includes the depth model.
  std::printf("ApplyDepthModel 640x480: best of 10 = %.2f ms\n", best_ms);
  // What it must do at that size: noise moves many readings (a third here; quantized disparity
  // keeps the rest), none becomes NaN or negative.
  int changed = 0, bad = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      if (d.at(u, v) != scene.at(u, v)) ++changed;
      if (!(d.at(u, v) >= 0)) ++bad;
    }
  }
  EXPECT_GT(changed, kW * kH / 5);
  EXPECT_EQ(bad, 0);
}

}  // namespace
}  // namespace tandem::sensor

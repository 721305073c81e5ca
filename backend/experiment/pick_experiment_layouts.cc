// Paper 000's experiment scenes: the default layout, close rows, partly occluded rows and
// random layouts of the base scene's objects (GenerateExperimentScenes).
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment/pick_experiment.h"

namespace tandem::experiment {
namespace {

// ---------------------------------------------------------------------------------------------
// Layouts.

/** A circle around the mesh's vertical axis that holds it at any yaw, and its base. */
struct Footprint {
  double radius_m = 0;
  double height_m = 0;
  double min_z_m = 0;
};

Footprint FootprintOf(const scene::SceneObject& o) {
  Footprint f;
  double max_z = -1e9;
  f.min_z_m = 1e9;
  for (const auto& p : o.mesh->positions) {
    f.radius_m = std::max(f.radius_m, std::hypot(double{p.x()}, double{p.y()}));
    f.min_z_m = std::min(f.min_z_m, double{p.z()});
    max_z = std::max(max_z, double{p.z()});
  }
  f.height_m = max_z - f.min_z_m;
  return f;
}

/** An object's footprint centre in the table frame T. */
struct Spot {
  double x = 0, y = 0, r = 0;
};

bool Clear(const std::vector<Spot>& placed, const Spot& s, double gap_m) {
  for (const Spot& o : placed) {
    if (std::hypot(o.x - s.x, o.y - s.y) < o.r + s.r + gap_m) return false;
  }
  return true;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::vector<int> Shuffled(int n, std::mt19937_64& rng) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % static_cast<uint64_t>(i + 1)]);
  return order;
}

/** Stands object i upright on the table top at (x, y) of T with a yaw about z. */
void PlaceOnTable(scene::Scene& s, int i, const Spot& at, double yaw_rad, const Footprint& f) {
  s.objects[i].X_WO = s.table.X_WT * Eigen::Translation3d(at.x, at.y, -f.min_z_m) *
                      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
}

/** Places one row along T's y at x, neighbours `gap` apart, centred; false if it overflows. */
bool Row(const std::vector<int>& ids, const std::vector<Footprint>& fp, double x, double gap,
         double max_abs_y, std::vector<Spot>& spots) {
  double width = 0;
  for (int i : ids) width += 2 * fp[i].radius_m;
  width += gap * (static_cast<double>(ids.size()) - 1);
  if (width > 2 * max_abs_y) return false;
  double y = -0.5 * width;
  for (int i : ids) {
    spots[i] = {x, y + fp[i].radius_m, fp[i].radius_m};
    y += 2 * fp[i].radius_m + gap;
  }
  return true;
}

bool LayoutClose(const std::vector<Footprint>& fp, const ExperimentLayoutParams& p,
                 std::mt19937_64& rng, std::vector<Spot>& spots) {
  const int n = static_cast<int>(fp.size());
  const std::vector<int> order = Shuffled(n, rng);
  const std::vector<int> front(order.begin(), order.begin() + (n + 1) / 2);
  const std::vector<int> back(order.begin() + (n + 1) / 2, order.end());
  double rf = 0, rb = 0;
  for (int i : front) rf = std::max(rf, fp[i].radius_m);
  for (int i : back) rb = std::max(rb, fp[i].radius_m);
  const double xf = p.min_x_m + 0.04, xb = xf + rf + rb + p.close_gap_m;
  if (xb > p.max_x_m) return false;
  return Row(front, fp, xf, p.close_gap_m, p.max_abs_y_m, spots) &&
         Row(back, fp, xb, p.close_gap_m, p.max_abs_y_m, spots);
}

// The taller half in a front row; each of the others right behind one of them (as seen from
// the robot, which stands on T's -x side), shifted sideways a little, so the front one hides
// part of it from the head camera.
bool LayoutOccluded(const std::vector<Footprint>& fp, const ExperimentLayoutParams& p,
                    std::mt19937_64& rng, std::vector<Spot>& spots) {
  const int n = static_cast<int>(fp.size());
  std::vector<int> by_height = Shuffled(n, rng);
  std::stable_sort(by_height.begin(), by_height.end(),
                   [&](int a, int b) { return fp[a].height_m > fp[b].height_m; });
  const int nf = (n + 1) / 2;
  std::vector<int> front(by_height.begin(), by_height.begin() + nf);
  std::vector<int> back(by_height.begin() + nf, by_height.end());
  for (int attempt = 0; attempt < 200; ++attempt) {
    const std::vector<int> fo = Shuffled(nf, rng), bo = Shuffled(n - nf, rng);
    std::vector<int> row(nf);
    for (int k = 0; k < nf; ++k) row[k] = front[fo[k]];
    double rf = 0;
    for (int i : row) rf = std::max(rf, fp[i].radius_m);
    const double xf = p.min_x_m + 0.04;
    // Front neighbours far enough apart for the back objects between them.
    double gap = 0;
    for (int i : back) gap = std::max(gap, fp[i].radius_m);
    if (!Row(row, fp, xf, gap, p.max_abs_y_m, spots)) gap = p.min_gap_m;
    if (!Row(row, fp, xf, gap, p.max_abs_y_m, spots)) return false;
    std::vector<Spot> placed;
    placed.reserve(n);
    for (int i : row) placed.push_back(spots[i]);
    bool ok = true;
    for (int k = 0; k < n - nf && ok; ++k) {
      const int i = back[bo[k]];
      const Spot& f = spots[row[k % nf]];
      const double shift = Uniform(rng, -0.5, 0.5) * f.r;
      Spot s{f.x + f.r + fp[i].radius_m + p.min_gap_m, f.y + shift, fp[i].radius_m};
      ok =
          s.x <= p.max_x_m && std::abs(s.y) + s.r <= p.max_abs_y_m && Clear(placed, s, p.min_gap_m);
      placed.push_back(s);
      spots[i] = s;
    }
    if (ok) return true;
  }
  return false;
}

bool LayoutRandom(const std::vector<Footprint>& fp, const ExperimentLayoutParams& p,
                  std::mt19937_64& rng, std::vector<Spot>& spots) {
  const int n = static_cast<int>(fp.size());
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::vector<Spot> placed;
    bool ok = true;
    for (int i : Shuffled(n, rng)) {
      const double r = fp[i].radius_m;
      bool found = false;
      for (int t = 0; t < 500 && !found; ++t) {
        const Spot s{Uniform(rng, p.min_x_m, p.max_x_m),
                     Uniform(rng, -p.max_abs_y_m + r, p.max_abs_y_m - r), r};
        if (!Clear(placed, s, p.min_gap_m)) continue;
        placed.push_back(s);
        spots[i] = s;
        found = true;
      }
      ok = ok && found;
      if (!ok) break;
    }
    if (ok) return true;
  }
  return false;
}

}  // namespace

const char* LayoutKindName(LayoutKind kind) {
  switch (kind) {
    case LayoutKind::kDefault:
      return "default";
    case LayoutKind::kClose:
      return "close";
    case LayoutKind::kOccluded:
      return "occluded";
    case LayoutKind::kRandom:
      return "random";
  }
  return "?";
}

std::vector<ExperimentScene> GenerateExperimentScenes(const scene::Scene& base, int count,
                                                      uint64_t seed,
                                                      const ExperimentLayoutParams& params) {
  if (count < 1 || count > 100)
    throw std::invalid_argument("scenes: " + std::to_string(count) + " is out of range [1, 100]");
  if (!(params.min_x_m < params.max_x_m) || !(params.max_abs_y_m > 0))
    throw std::invalid_argument("ExperimentLayoutParams: min_x_m < max_x_m and max_abs_y_m > 0");
  std::vector<Footprint> fp;
  for (const auto& o : base.objects) fp.push_back(FootprintOf(o));
  std::vector<ExperimentScene> out;
  constexpr LayoutKind kCycle[3] = {LayoutKind::kClose, LayoutKind::kOccluded, LayoutKind::kRandom};
  for (int k = 0; k < count; ++k) {
    ExperimentScene s;
    s.kind = k == 0 ? LayoutKind::kDefault : kCycle[(k - 1) % 3];
    s.name = "s" + std::to_string(k + 1) + "-" + LayoutKindName(s.kind);
    s.scene = base;
    s.scene.name = s.name;
    s.scene.source.clear();
    if (s.kind != LayoutKind::kDefault) {
      std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(k));
      std::vector<Spot> spots(fp.size());
      const bool ok = s.kind == LayoutKind::kClose      ? LayoutClose(fp, params, rng, spots)
                      : s.kind == LayoutKind::kOccluded ? LayoutOccluded(fp, params, rng, spots)
                                                        : LayoutRandom(fp, params, rng, spots);
      if (!ok) {
        throw std::invalid_argument(std::string("layout '") + LayoutKindName(s.kind) + "': the " +
                                    std::to_string(fp.size()) +
                                    " objects do not fit the band (ExperimentLayoutParams)");
      }
      for (size_t i = 0; i < fp.size(); ++i)
        PlaceOnTable(s.scene, static_cast<int>(i), spots[i], Uniform(rng, -M_PI, M_PI), fp[i]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace tandem::experiment

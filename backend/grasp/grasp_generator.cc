#include "grasp/grasp_generator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "grasp/internal_gripper_check.h"
#include "grasp/surface_sampler.h"

namespace tandem::grasp {
namespace {

using internal::CheckedGrasp;

/** Edge grasps start with the tool frame this far outside the edge, meters... */
constexpr double kEdgeBack = 0.005;
/** ...and go at most this far past it (a lip is held near its edge), meters. */
constexpr double kEdgeMaxDepth = 0.015;

/** What the candidate generators know of the object. */
struct ObjectShape {
  SurfaceSamples samples;
  Eigen::Vector3d axis_xy0;  // a point on the vertical axis at z = 0
  Eigen::Vector3d centroid;  // area centroid of the surface
  double top_z = 0;
  /** Open vessel: radius of its rim (mean radius of the top ring), else nullopt. */
  std::optional<double> rim_radius;
  double rim_z = 0;
  /** Largest distance of a sample from the axis, and the mean height of the samples
   * within 1 mm of it: the outer edge (lip). */
  double edge_radius = 0;
  double edge_z = 0;
};

ObjectShape Analyse(const scene::TriMesh& mesh, const GraspParams& params) {
  ObjectShape s;
  s.samples = SampleSurface(mesh, params.search.sample_spacing_m, params.seed);
  const Eigen::AlignedBox3f box = mesh.Bounds();
  s.axis_xy0 = Eigen::Vector3d(box.center().x(), box.center().y(), 0);
  s.top_z = box.max().z();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : s.samples.points) sum += p.cast<double>();
  s.centroid = sum / static_cast<double>(s.samples.points.size());
  // The top ring: samples within 3 mm of the top. A hole in it (no sample within 30% of
  // the largest radius) makes the object an open vessel with a rim to pinch.
  double r_min = 1e9, r_max = 0, r_sum = 0, z_sum = 0;
  int n = 0;
  for (const auto& p : s.samples.points) {
    if (p.z() < s.top_z - 0.003) continue;
    const double r = (p.cast<double>() - s.axis_xy0).head<2>().norm();
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
    r_sum += r;
    z_sum += p.z();
    ++n;
  }
  if (n > 0 && r_min > 0.3 * r_max) {
    s.rim_radius = r_sum / n;
    s.rim_z = z_sum / n;
  }
  for (const auto& p : s.samples.points) {
    s.edge_radius = std::max(s.edge_radius, (p.cast<double>() - s.axis_xy0).head<2>().norm());
  }
  z_sum = 0;
  n = 0;
  for (const auto& p : s.samples.points) {
    if ((p.cast<double>() - s.axis_xy0).head<2>().norm() < s.edge_radius - 0.001) continue;
    z_sum += p.z();
    ++n;
  }
  s.edge_z = z_sum / std::max(n, 1);
  return s;
}

/** A rotation with columns (approach, closing, approach x closing). */
Eigen::Matrix3d Frame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  Eigen::Matrix3d R;
  R.col(0) = approach.normalized();
  R.col(1) = closing.normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

Eigen::Isometry3d Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& origin) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = origin;
  return X;
}

double Score(const CheckedGrasp& g, const ObjectShape& s, const GraspParams& p) {
  const double cos_cone = 1.0 / std::sqrt(1.0 + std::pow(p.gripper.friction_coefficient, 2));
  const double align = std::clamp((g.alignment - cos_cone) / (1.0 - cos_cone), 0.0, 1.0);
  // Distance from the centroid to the line between the contacts (G's y axis).
  const Eigen::Vector3d o = g.X_OG.translation(), y = g.X_OG.linear().col(1);
  const Eigen::Vector3d d = (s.centroid - o) - (s.centroid - o).dot(y) * y;
  const double com = std::exp(-d.norm() / 0.05);
  const double margin = std::clamp(1.0 - g.width_m / p.gripper.max_opening_m, 0.0, 1.0);
  return 0.4 * align + 0.3 * com + 0.3 * margin;
}

GraspCandidate ToCandidate(const CheckedGrasp& g, const ObjectShape& s, const GraspParams& p,
                           const char* kind) {
  GraspCandidate c;
  c.X_OG = g.X_OG;
  c.width_m = g.width_m;
  c.pregrasp_opening_m = g.opening_m;
  c.score = Score(g, s, p);
  c.kind = kind;
  return c;
}

/**
 * The deepest of the origins `origin(depth)` for depth = 0, step, 2 step, ... < max_depth
 * (deepest first) that passes the checks: a power grasp holds the most.
 */
template <typename OriginAt>
std::optional<CheckedGrasp> DeepestValid(const ObjectShape& s, const Eigen::Matrix3d& R,
                                         OriginAt origin_at, double max_depth, double opening,
                                         const GraspParams& p) {
  constexpr double kStep = 0.005;
  for (int k = static_cast<int>(std::floor(max_depth / kStep)); k >= 0; --k) {
    auto g = internal::CheckGrasp(s.samples, Pose(R, origin_at(k * kStep)), opening, p);
    if (g) return g;
  }
  return std::nullopt;
}

void SideGrasps(const ObjectShape& s, const GraspParams& p, std::vector<GraspCandidate>& out) {
  const GripperParams& gp = p.gripper;
  const double z0 = p.search.support_clearance_m + gp.finger_width_m / 2;
  for (double h = z0; h <= s.top_z - 0.005; h += p.search.side_height_step_m) {
    for (int k = 0; k < p.search.side_yaws; ++k) {
      const double yaw = 2 * M_PI * k / p.search.side_yaws;
      const Eigen::Vector3d radial(std::cos(yaw), std::sin(yaw), 0);
      const Eigen::Matrix3d R = Frame(-radial, Eigen::Vector3d(-radial.y(), radial.x(), 0));
      const Eigen::Vector3d c = s.axis_xy0 + Eigen::Vector3d(0, 0, h);
      // depth: how far behind the tool frame (into the hand) the axis lies.
      auto origin = [&](double depth) { return Eigen::Vector3d(c - depth * radial); };
      auto g = DeepestValid(s, R, origin, gp.finger_depth_m - gp.tip_offset_m, gp.max_opening_m, p);
      if (g) out.push_back(ToCandidate(*g, s, p, "side"));
    }
  }
}

void TopGrasps(const ObjectShape& s, const GraspParams& p, std::vector<GraspCandidate>& out) {
  const GripperParams& gp = p.gripper;
  for (int k = 0; k < p.search.top_yaws; ++k) {
    const double yaw = M_PI * k / p.search.top_yaws;
    const Eigen::Matrix3d R =
        Frame(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0));
    const Eigen::Vector3d top = s.axis_xy0 + Eigen::Vector3d(0, 0, s.top_z);
    auto origin = [&](double depth) { return Eigen::Vector3d(top - Eigen::Vector3d(0, 0, depth)); };
    auto g = DeepestValid(s, R, origin, gp.finger_depth_m - gp.tip_offset_m, gp.max_opening_m, p);
    if (g) out.push_back(ToCandidate(*g, s, p, "top"));
  }
}

void RimGrasps(const ObjectShape& s, const GraspParams& p, std::vector<GraspCandidate>& out) {
  if (!s.rim_radius) return;
  // Pre-shape for the search: a wall up to 2 cm thick plus the clearance on both sides.
  const double opening =
      std::min(p.gripper.max_opening_m, 0.02 + 2 * p.search.pregrasp_clearance_m);
  for (int k = 0; k < p.search.rim_positions; ++k) {
    const double theta = 2 * M_PI * k / p.search.rim_positions;
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0);
    const Eigen::Vector3d rim =
        s.axis_xy0 + *s.rim_radius * radial + Eigen::Vector3d(0, 0, s.rim_z);
    for (double tilt_deg : p.search.rim_tilts_deg) {
      const double b = tilt_deg * M_PI / 180;
      const Eigen::Vector3d approach =
          -std::cos(b) * Eigen::Vector3d::UnitZ() - std::sin(b) * radial;
      const Eigen::Vector3d closing = std::cos(b) * radial - std::sin(b) * Eigen::Vector3d::UnitZ();
      const Eigen::Matrix3d R = Frame(approach, closing);
      auto origin = [&](double depth) { return Eigen::Vector3d(rim + depth * approach); };
      auto g = DeepestValid(s, R, origin, 0.03, opening, p);
      if (g) out.push_back(ToCandidate(*g, s, p, "rim"));
    }
  }
}

void EdgeGrasps(const ObjectShape& s, const GraspParams& p, std::vector<GraspCandidate>& out) {
  // Only objects the hand cannot close across from the side (plates, saucers, bowls).
  if (2 * s.edge_radius <= p.gripper.max_opening_m - 2 * p.search.min_clearance_m) return;
  // The lower finger slides into the narrow gap between the lip and the support: pre-shape
  // with the (smaller) edge clearance.
  GraspParams ep = p;
  ep.search.pregrasp_clearance_m = p.search.edge_clearance_m;
  // Search window: a lip up to 2 cm thick plus the clearance on both sides.
  const double opening =
      std::min(p.gripper.max_opening_m, 0.02 + 2 * ep.search.pregrasp_clearance_m);
  for (int k = 0; k < p.search.edge_positions; ++k) {
    const double theta = 2 * M_PI * k / p.search.edge_positions;
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0);
    const Eigen::Vector3d edge =
        s.axis_xy0 + s.edge_radius * radial + Eigen::Vector3d(0, 0, s.edge_z);
    for (double tilt_deg : p.search.edge_tilts_deg) {
      const double b = tilt_deg * M_PI / 180;
      // From outside towards the axis, tilted down by b; closing in the same vertical plane.
      const Eigen::Vector3d approach =
          -std::cos(b) * radial - std::sin(b) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d closing =
          -std::sin(b) * radial + std::cos(b) * Eigen::Vector3d::UnitZ();
      const Eigen::Matrix3d R = Frame(approach, closing);
      // depth: how far past the edge the tool frame goes (the tips reach tip_offset further).
      auto origin = [&](double depth) {
        return Eigen::Vector3d(edge + (depth - kEdgeBack) * approach);
      };
      auto g = DeepestValid(s, R, origin, kEdgeBack + kEdgeMaxDepth, opening, ep);
      if (g) out.push_back(ToCandidate(*g, s, p, "edge"));
    }
  }
}

/** Best `keep` of `grasps` by score, stable (ties keep generation order). */
void KeepBest(std::vector<GraspCandidate>& grasps, int keep) {
  std::stable_sort(
      grasps.begin(), grasps.end(),
      [](const GraspCandidate& a, const GraspCandidate& b) { return a.score > b.score; });
  if (static_cast<int>(grasps.size()) > keep) grasps.resize(static_cast<size_t>(keep));
}

}  // namespace

std::vector<GraspCandidate> GenerateGrasps(const scene::TriMesh& mesh_O,
                                           const GraspParams& params) {
  params.Validate();
  const ObjectShape shape = Analyse(mesh_O, params);
  std::vector<GraspCandidate> all;
  for (auto* generate : {&SideGrasps, &TopGrasps, &RimGrasps, &EdgeGrasps}) {
    std::vector<GraspCandidate> kind;
    generate(shape, params, kind);
    KeepBest(kind, params.search.max_per_kind);
    all.insert(all.end(), kind.begin(), kind.end());
  }
  KeepBest(all, static_cast<int>(all.size()));
  return all;
}

}  // namespace tandem::grasp

#include "grasp/internal_gripper_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tandem::grasp::internal {
namespace {

/** Centring passes before a pose whose contacts keep moving is given up. */
constexpr int kMaxCentring = 4;
/** Contacts that move less than this between passes have settled, meters. */
constexpr float kSettledM = 1e-5f;
/** Fewest samples between the closed pads. */
constexpr int kMinHeldPoints = 8;

/** The two contacts of the closing fingers: extreme y of the points between the pads. */
struct Contacts {
  float y_left = -std::numeric_limits<float>::infinity();  // finger at +y stops here
  float y_right = std::numeric_limits<float>::infinity();  // finger at -y stops here
  int held = 0;
  bool found() const { return held > 0; }
};

/** Samples in G, plus which lie in the pads' slab (x within the fingers, |z| within). */
struct PointsInG {
  std::vector<Eigen::Vector3f> p;
  std::vector<float> ny;  // normal . y (signed: > 0 faces the +y finger)
};

PointsInG ToGripper(const SurfaceSamples& s, const Eigen::Isometry3d& X_OG) {
  const Eigen::Isometry3f X_GO = X_OG.inverse().cast<float>();
  PointsInG g;
  g.p.resize(s.points.size());
  g.ny.resize(s.points.size());
  const Eigen::Vector3f y_O = X_OG.linear().col(1).cast<float>();
  for (size_t i = 0; i < s.points.size(); ++i) {
    g.p[i] = X_GO * s.points[i];
    g.ny[i] = s.normals[i].dot(y_O);
  }
  return g;
}

struct Slab {
  float x_lo, x_hi, half_z;
  bool Contains(const Eigen::Vector3f& p) const {
    return p.x() >= x_lo && p.x() <= x_hi && std::abs(p.z()) <= half_z;
  }
};

Slab PadSlab(const GripperParams& g) {
  const float tip = static_cast<float>(g.tip_offset_m);
  return {tip - static_cast<float>(g.finger_depth_m), tip,
          static_cast<float>(g.finger_width_m / 2)};
}

Contacts FindContacts(const PointsInG& g, const Slab& slab, float half_opening) {
  Contacts c;
  for (const Eigen::Vector3f& p : g.p) {
    if (!slab.Contains(p) || std::abs(p.y()) >= half_opening) continue;
    c.y_left = std::max(c.y_left, p.y());
    c.y_right = std::min(c.y_right, p.y());
    ++c.held;
  }
  return c;
}

/** True when a sample lies where a finger (open) or the palm is, or passed on the approach. */
bool Collides(const PointsInG& g, const Slab& slab, float half_opening, const GripperParams& gp) {
  const float thick = static_cast<float>(gp.finger_thickness_m);
  const float palm_y = static_cast<float>(gp.palm_size_m.y() / 2);
  const float palm_z = static_cast<float>(gp.palm_size_m.z() / 2);
  for (const Eigen::Vector3f& p : g.p) {
    if (p.x() > slab.x_hi) continue;  // beyond the fingertips: never reached
    const float ay = std::abs(p.y());
    if (std::abs(p.z()) <= slab.half_z && ay >= half_opening && ay <= half_opening + thick) {
      return true;  // a finger, at its final place or on its way there
    }
    if (p.x() < slab.x_lo && ay <= palm_y && std::abs(p.z()) <= palm_z) return true;  // palm
  }
  return false;
}

/** Lowest z in O of the palm and both (open) fingers. */
double LowestGripperZ(const Eigen::Isometry3d& X_OG, double half_opening, const GripperParams& gp) {
  const double tip = gp.tip_offset_m, x_lo = tip - gp.finger_depth_m;
  double lowest = std::numeric_limits<double>::infinity();
  auto box = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                              (k & 4) ? hi.z() : lo.z());
      lowest = std::min(lowest, (X_OG * c).z());
    }
  };
  const double t = gp.finger_thickness_m, hz = gp.finger_width_m / 2;
  box({x_lo, half_opening, -hz}, {tip, half_opening + t, hz});
  box({x_lo, -half_opening - t, -hz}, {tip, -half_opening, hz});
  const Eigen::Vector3d palm = gp.palm_size_m / 2;
  box({x_lo - gp.palm_size_m.x(), -palm.y(), -palm.z()}, {x_lo, palm.y(), palm.z()});
  return lowest;
}

/**
 * Best side . (n . y) among samples within `band` of the contact plane y = y_c inside the
 * slab: how squarely the surface there faces the finger on the `side` (+1: the +y finger,
 * -1: the -y one). Samples of the far face of a thin wall can lie within the band too, but
 * face away from this finger and do not count.
 */
float ContactAlignment(const PointsInG& g, const Slab& slab, float y_c, float band,
                       float half_opening, float side) {
  float best = 0;
  for (size_t i = 0; i < g.p.size(); ++i) {
    const Eigen::Vector3f& p = g.p[i];
    if (slab.Contains(p) && std::abs(p.y()) < half_opening && std::abs(p.y() - y_c) <= band) {
      best = std::max(best, side * g.ny[i]);
    }
  }
  return best;
}

}  // namespace

std::optional<CheckedGrasp> CheckGrasp(const SurfaceSamples& samples, const Eigen::Isometry3d& X_OG,
                                       double search_opening_m, const GraspParams& params) {
  const GripperParams& gp = params.gripper;
  const GraspSearchParams& sp = params.search;
  const Slab slab = PadSlab(gp);
  PointsInG g = ToGripper(samples, X_OG);
  Contacts c = FindContacts(g, slab, static_cast<float>(search_opening_m / 2));
  const double width_limit = gp.max_opening_m - 2 * sp.min_clearance_m;
  // Both fingers move together (a mimic joint), so the gripper centres itself on the
  // contacts and pre-shapes to width + 2 x clearance. The new window can take in points
  // the search window missed (or drop some), so repeat until the contacts stay put: only
  // then do the closed pads lie at +-width/2 on the surface.
  float shift = 0;  // y of the current centre in the original G
  double opening = 0;
  bool settled = false;
  for (int iter = 0; iter < kMaxCentring && !settled; ++iter) {
    if (!c.found() || c.y_left - c.y_right > width_limit) return std::nullopt;
    const float centre = 0.5f * (c.y_left + c.y_right);
    for (Eigen::Vector3f& p : g.p) p.y() -= centre;
    shift += centre;
    opening =
        std::min(gp.max_opening_m, double(c.y_left - c.y_right) + 2 * sp.pregrasp_clearance_m);
    const Contacts next = FindContacts(g, slab, static_cast<float>(opening / 2));
    settled = next.found() && std::abs(next.y_left - (c.y_left - centre)) < kSettledM &&
              std::abs(next.y_right - (c.y_right - centre)) < kSettledM;
    c = next;
  }
  if (!settled) return std::nullopt;
  // A pad must hold a patch, not graze a sample or two.
  if (c.held < kMinHeldPoints || c.y_left - c.y_right < sp.sample_spacing_m) return std::nullopt;
  CheckedGrasp out;
  out.X_OG = X_OG * Eigen::Translation3d(0, shift, 0);
  out.opening_m = opening;
  const float half_open = static_cast<float>(opening / 2);
  if (Collides(g, slab, half_open, gp)) return std::nullopt;
  if (LowestGripperZ(out.X_OG, out.opening_m / 2, gp) < sp.support_clearance_m) {
    return std::nullopt;
  }
  const float band = static_cast<float>(std::max(1e-3, sp.sample_spacing_m));
  const float align = std::min(ContactAlignment(g, slab, c.y_left, band, half_open, 1),
                               ContactAlignment(g, slab, c.y_right, band, half_open, -1));
  // The friction cone: the contact normal within atan(mu) of the closing axis.
  if (align < 1.0 / std::sqrt(1.0 + gp.friction_coefficient * gp.friction_coefficient)) {
    return std::nullopt;
  }
  out.width_m = c.y_left - c.y_right;
  out.alignment = align;
  out.held_points = c.held;
  return out;
}

}  // namespace tandem::grasp::internal

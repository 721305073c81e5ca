#pragma once
/** @file Checks one gripper pose against an object's surface samples (GenerateGrasps). */

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "grasp/grasp_types.h"
#include "grasp/surface_sampler.h"

namespace tandem::grasp::internal {

/** A pose that passed every check: centred between its contacts, with its figures. */
struct CheckedGrasp {
  Eigen::Isometry3d X_OG;
  double width_m = 0;
  double opening_m = 0;
  /** min over both contacts of the normal facing that finger along y (n . y at the +y
   * pad, -n . y at the -y pad): 1 = the normals line up with the closing axis. */
  double alignment = 0;
  /** Points of the object between the pads (how much the pads hold). */
  int held_points = 0;
};

/**
 * Closes the gripper at X_OG (pre-shaped to `search_opening_m`) on the samples and checks:
 * something lies between the pads; the closed width fits (<= max opening - 2 x min
 * clearance); centring the fingers on the contacts and pre-shaping to width + 2 x
 * clearance leaves the contacts where they were (re-centred a few times, else rejected),
 * so the closed pads lie at +-width/2 on the surface; at least a few samples and one
 * sample spacing of width lie between the pads; neither finger nor the palm (swept back
 * along -x to infinity, i.e. the whole approach) touches a sample; the gripper stays above
 * the support plane; at each contact the surface facing that finger has its normal in the
 * friction cone. Returns nullopt when a check fails.
 */
std::optional<CheckedGrasp> CheckGrasp(const SurfaceSamples& samples, const Eigen::Isometry3d& X_OG,
                                       double search_opening_m, const GraspParams& params);

}  // namespace tandem::grasp::internal

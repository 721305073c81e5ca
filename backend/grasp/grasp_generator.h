#pragma once
/** @file Precomputed grasps of an object mesh (paper 000, sec. IV; generated once per mesh). */

#include <vector>

#include "grasp/grasp_types.h"
#include "scene/mesh.h"

namespace tandem::grasp {

/**
 * Grasps of a rigid object standing upright on a support, its mesh in frame O with z up
 * and the support plane at z = 0 (scene::MakeBuiltinObject's convention). Candidates come
 * from four shape primitives around the vertical axis through the center of the mesh's
 * bounds:
 *  - "side": horizontal approach towards the axis from `side_yaws` directions at heights
 *    every `side_height_step_m`, as deep into the hand as the palm allows;
 *  - "top": approach straight down over the axis, closing along `top_yaws` directions,
 *    as deep as the palm allows (small objects, across the whole top);
 *  - "rim": for open vessels (the top ring of samples has a hole), pinching the wall at
 *    `rim_positions` places with the approach tilted by each of `rim_tilts_deg`;
 *  - "edge": for objects wider than the hand (outer diameter > max opening - 2 x min
 *    clearance: plates, saucers, bowls), pinching the outer lip at `edge_positions`
 *    places around the largest radius, at the lip's height: the approach comes from
 *    outside towards the axis tilted down by each of `edge_tilts_deg`, closing in the same
 *    vertical plane across the lip's thickness (one finger above the lip, one under it),
 *    the tool frame at most 15 mm past the edge; pre-shaped with `edge_clearance_m`.
 * Each candidate is checked against surface samples (spacing `sample_spacing_m`, seeded):
 * the gripper centres itself on the contacts until they settle, so both pads touch the
 * surface at +-width/2 and hold at least a few samples; the closed width fits the gripper;
 * fingers and palm do not penetrate the object anywhere along the approach; the gripper
 * stays above the support; and at each contact the surface facing that finger has its
 * normal within the friction cone of the closing axis (the antipodal condition). Score in
 * [0, 1]: 0.4 x normal alignment (n.y rescaled over the cone) + 0.3 x closeness of the
 * grasp axis to the object's area centroid (exp(-d/5 cm): less torque while lifting) +
 * 0.3 x width margin (1 - width/max opening). At most `max_per_kind` per kind, all sorted
 * by score (ties keep generation order).
 * Deterministic. Throws std::invalid_argument for bad params or a mesh without area.
 */
std::vector<GraspCandidate> GenerateGrasps(const scene::TriMesh& mesh_O,
                                           const GraspParams& params = {});

}  // namespace tandem::grasp

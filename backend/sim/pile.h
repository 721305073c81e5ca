#pragma once
/** @file Dropping a scene's pile of natural objects onto its table in physics (paper 001). */

#include <string>
#include <vector>

#include "scene/robot_model.h"
#include "scene/world.h"
#include "sim/sim_world.h"

namespace tandem::sim {

/** How long to let a pile fall and what counts as having left the table. */
struct PileParams {
  /** Simulated time at most, s (> 0); a pile of 8 from ~0.3 m comes to rest in 1-2 s. */
  double max_s = 5.0;
  /** The physics world's parameters (its rest thresholds decide "settled"). */
  SimParams sim;
};

/** What SettlePile did. */
struct PileOutcome {
  /** Simulated seconds until every object was at rest (max_s if they were not). */
  double settle_s = 0;
  /** At rest by the world's speed thresholds, or (after max_s) moved < 1 mm in a further 0.25 s. */
  bool at_rest = false;
  /**
   * Names of the objects that ended more than 5 cm below the table top (by the center of
   * their mesh's bounds) and were removed from the scene, in their former order.
   */
  std::vector<std::string> removed;
};

/**
 * Lets every object of `scene` fall and settle in a SimWorld built from the scene with the
 * robot held at q (model order; keep the arm clear of the drop region), writes the resting
 * poses into scene.objects, removes the objects that fell off the table (relabelling the rest
 * 1..N and the table N+1) and clears scene.pile. Deterministic: the same scene, robot, q and
 * params give the same poses. Objects not from a pile settle too (a scene already at rest
 * stays put within a few mm). Throws std::invalid_argument as SimWorld does (q's size, bad
 * params). Not thread-safe for one scene.
 */
PileOutcome SettlePile(scene::Scene& scene, const scene::RobotModel& robot,
                       const std::vector<double>& q, const PileParams& params = {});

}  // namespace tandem::sim

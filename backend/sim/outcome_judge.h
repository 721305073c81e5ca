#pragma once
/**
 * @file The outcome judge's questions that need the truth (issue 12): which object a perceived
 * one really is. Task code asks it only to score what happened (a pick's outcome names the
 * object it lifted), never to decide what to do.
 */

#include <Eigen/Core>

#include "sim/sim_world.h"

namespace tandem::sim {

/** The scene object whose frame origin lies nearest p_W, within max_m; -1 when none does. */
int ObjectNear(const SimWorld& world, const Eigen::Vector3d& p_W, double max_m);

}  // namespace tandem::sim

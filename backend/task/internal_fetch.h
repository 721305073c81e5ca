#pragma once
/**
 * @file The geometry of paper 002's fetch (fetch_geometry.cc), shared by its stages
 * (fetch_back.cc) and tests: the pose of a segmented object, the strategies' grasps and the
 * free places on the table's near edge.
 */

#include <Eigen/Geometry>
#include <vector>

#include "perception/table_scene.h"
#include "task/fetch_back.h"

namespace tandem::task::internal {

/** O of a segmented object: its footprint centre on the table plane, x along its long axis. */
Eigen::Isometry3d FootprintPose(const perception::TableScene& scene,
                                const perception::TableObject& o);

/**
 * Strategy 1's top grasp X_WG: the tool's x down, closing across the footprint's narrow side,
 * the centre at the centroid's height plus the offset interpolated for the table's height.
 */
Eigen::Isometry3d TopGrasp(const perception::TableScene& scene, const perception::TableObject& o,
                           double table_height_m, const FetchParams& p);

/** A side grasp X_WG: horizontal approach from the arm's shoulder, fingers closing sideways. */
Eigen::Isometry3d SideGrasp(const perception::TableScene& scene, const perception::TableObject& o,
                            const Eigen::Vector3d& shoulder_W, const FetchParams& p);

/**
 * Free places (world x, y) for `moved` on the line near the seen table's near edge, clear of
 * the other objects and out of `target`'s corridor, best first (right of `moved` first: the
 * arm is on the robot's right, as the paper's pre-defined place).
 */
std::vector<Eigen::Vector2d> FreePlaces(const perception::TableScene& scene,
                                        const perception::TableObject& moved,
                                        const perception::TableObject& target,
                                        const FetchParams& p);

}  // namespace tandem::task::internal

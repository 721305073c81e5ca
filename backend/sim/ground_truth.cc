#include "sim/ground_truth.h"

namespace tandem::sim {

std::vector<Eigen::Isometry3d> TrueObjectPoses(const SimWorld& world) {
  return world.ObjectPoses();
}

}  // namespace tandem::sim

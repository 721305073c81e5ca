#include "sim/sensor_scene.h"

#include "sim/ground_truth.h"

namespace tandem::sim {

std::vector<Eigen::Isometry3d> SensorScenePoses(const SimWorld& world) {
  return TrueObjectPoses(world);
}

}  // namespace tandem::sim

#include "sim/outcome_judge.h"

#include "sim/ground_truth.h"

namespace tandem::sim {

int ObjectNear(const SimWorld& world, const Eigen::Vector3d& p_W, double max_m) {
  const auto poses = TrueObjectPoses(world);
  int best = -1;
  double best_d = max_m;
  for (size_t i = 0; i < poses.size(); ++i) {
    const double d = (poses[i].translation() - p_W).norm();
    if (d <= best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

}  // namespace tandem::sim

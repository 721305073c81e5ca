#include "sim/pile.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/ground_truth.h"

namespace tandem::sim {
namespace {

/**
 * Below the table top by more than 5 cm, judged by the mesh's bounding-box center (its center
 * of mass in SimWorld): scanned meshes may have their frame's origin far from the mesh, where
 * SimWorld::ObjectFellOffTable, which looks at the origin, would misjudge them.
 */
bool FellOffTable(const scene::SceneObject& o, const scene::Table& table) {
  const Eigen::Vector3d c_W = o.X_WO * o.mesh->Bounds().center().cast<double>();
  return c_W.z() < table.X_WT.translation().z() - 0.05;
}

}  // namespace

PileOutcome SettlePile(scene::Scene& scene, const scene::RobotModel& robot,
                       const std::vector<double>& q, const PileParams& params) {
  if (!(params.max_s > 0)) {
    throw std::invalid_argument("PileParams.max_s = " + std::to_string(params.max_s) +
                                " must be > 0");
  }
  PileOutcome outcome;
  SimWorld sim(scene, robot, q, params.sim);
  sim.SetJointTargets(q);
  outcome.settle_s = sim.Settle(params.max_s);
  outcome.at_rest = outcome.settle_s < params.max_s;
  if (!outcome.at_rest) {
    // Speeds can stay above the rest thresholds while a body only rocks in place (a thin
    // scanned stone on the gravel): what counts is that nothing moves any more.
    const std::vector<Eigen::Isometry3d> before = sim::TrueObjectPoses(sim);
    sim.Step(0.25);
    const std::vector<Eigen::Isometry3d> after = sim::TrueObjectPoses(sim);
    double moved_m = 0;
    for (size_t i = 0; i < before.size(); ++i) {
      moved_m = std::max(moved_m, (after[i].translation() - before[i].translation()).norm());
    }
    outcome.at_rest = moved_m < 0.001;
  }
  sim.ApplyToScene(scene);
  std::vector<scene::SceneObject> kept;
  kept.reserve(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (FellOffTable(scene.objects[i], scene.table)) {
      outcome.removed.push_back(scene.objects[i].name);
    } else {
      kept.push_back(std::move(scene.objects[i]));
    }
  }
  scene.objects = std::move(kept);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    scene.objects[i].label = static_cast<uint16_t>(i + 1);
  }
  scene.table.label = static_cast<uint16_t>(scene.objects.size() + 1);
  scene.pile.reset();
  return outcome;
}

}  // namespace tandem::sim

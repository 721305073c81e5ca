#include "sim/outcome_judge.h"

#include "common/check.h"
#include "sim/ground_truth.h"

namespace tandem::sim {

OutcomeJudge::OutcomeJudge(const SimWorld& world, const scene::Scene& scene)
    : world_(&world), scene_(&scene) {}

int OutcomeJudge::object_count() const { return static_cast<int>(scene_->objects.size()); }

const std::string& OutcomeJudge::ObjectName(int i) const {
  TANDEM_DEMAND(i >= 0 && i < object_count());
  return scene_->objects[i].name;
}

int OutcomeJudge::ObjectNear(const Eigen::Vector3d& p_W, double max_m) const {
  return sim::ObjectNear(*world_, p_W, max_m);
}

std::vector<Eigen::Vector3d> OutcomeJudge::ObjectPositions() const {
  std::vector<Eigen::Vector3d> out;
  for (const auto& X : TrueObjectPoses(*world_)) out.push_back(X.translation());
  return out;
}

double OutcomeJudge::HeightAboveTable(int i) const {
  TANDEM_DEMAND(i >= 0 && i < object_count());
  return TrueObjectPoses(*world_)[i].translation().z() - scene_->table.X_WT.translation().z();
}

bool OutcomeJudge::has_bin() const { return scene_->bin.has_value(); }

bool OutcomeJudge::InBin(int i) const {
  TANDEM_DEMAND(i >= 0 && i < object_count());
  return scene_->bin && scene_->bin->Contains(TrueObjectPoses(*world_)[i].translation());
}

bool OutcomeJudge::ObjectLifted(int i, double lift_m) const {
  return world_->ObjectLifted(i, lift_m);
}
bool OutcomeJudge::ObjectToppled(int i) const { return world_->ObjectToppled(i); }
bool OutcomeJudge::ObjectFellOffTable(int i) const { return world_->ObjectFellOffTable(i); }
bool OutcomeJudge::ObjectTouchesLink(int i, const std::string& link) const {
  return world_->ObjectTouchesLink(i, link);
}
std::vector<RobotContact> OutcomeJudge::RobotContacts() const { return world_->RobotContacts(); }
double OutcomeJudge::support_force_N() const { return world_->support_force_N(); }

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

#include "experiment/oracle_world.h"

#include "common/check.h"
#include "grasp/grasp_cache.h"
#include "sim/ground_truth.h"

namespace tandem::experiment {

task::PlanningWorld OraclePlanningWorld(const task::PickRunner& runner) {
  task::PlanningWorld w;
  w.scene = runner.scene();
  runner.world().ApplyToScene(w.scene);
  w.has_support = true;
  w.support_legs = true;
  w.oracle = true;
  for (size_t i = 0; i < w.scene.objects.size(); ++i) {
    w.object_ids.push_back(static_cast<int>(i));
    w.models.push_back(w.scene.objects[i].name);
    w.grasps_O.emplace_back();
  }
  return w;
}

int OracleObjectIndex(const task::PickRunner& runner, const std::string& name) {
  const auto& objects = runner.scene().objects;
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::optional<task::PickRequest> OraclePick(task::PickRunner& runner, const std::string& name,
                                            std::string* names) {
  runner.Settle();  // the objects where physics holds them before the truth is read
  const int index = OracleObjectIndex(runner, name);
  if (index < 0) {
    if (names) {
      names->clear();
      for (const auto& o : runner.scene().objects) *names += (names->empty() ? "" : ", ") + o.name;
    }
    return std::nullopt;
  }
  runner.SetPlanningWorld(OraclePlanningWorld(runner));
  // Before a retry the oracle looks again: the truth as the failed grasp left it.
  runner.SetReperceive([&runner] { return std::optional(OraclePlanningWorld(runner)); });
  task::PickRequest r;
  r.perceived_object = index;
  return r;
}

std::vector<grasp::GraspCandidate> OracleGrasps(const task::PickRunner& runner, int index) {
  const auto& objects = runner.scene().objects;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(objects.size()));
  const grasp::GraspCache cache(runner.params().grasp_cache_dir, runner.params().grasp);
  return cache.Get(*objects[index].mesh, objects[index].name);
}

}  // namespace tandem::experiment

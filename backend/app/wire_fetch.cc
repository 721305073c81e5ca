// JSON of paper 002's fetch outcome (snake_case with unit suffixes).
#include "app/wire_fetch.h"

#include "app/table_command.h"
#include "app/wire_outcomes.h"

namespace tandem::app {
namespace {

nlohmann::json ObjectJson(const perception::TableScene& s, int id) {
  for (const auto& o : s.objects) {
    if (o.id == id) return TableObjectJson(o);
  }
  return nullptr;
}

}  // namespace

nlohmann::json FetchOutcomeJson(const task::FetchOutcome& o) {
  nlohmann::json j;
  j["status"] = task::StatusName(o.status);
  j["success"] = o.success();
  j["reason"] = o.reason;
  j["table_height_m"] = o.table_height_m ? nlohmann::json(*o.table_height_m) : nullptr;
  j["table_inliers"] = o.table_inliers;
  j["search_tilt_rad"] = o.search_tilt_rad;
  j["neck_angle_rad"] = o.neck_angle_rad ? nlohmann::json(*o.neck_angle_rad) : nullptr;
  j["strategy"] = o.strategy;
  j["strategy_auto"] = o.strategy_auto;
  const perception::TableScene& final_scene = o.rescene ? *o.rescene : o.scene;
  j["objects_seen"] = o.scene.objects.size();
  j["target"] = ObjectJson(final_scene, o.target_id);
  j["blocker"] = ObjectJson(o.scene, o.blocker_id);
  j["lifted"] = o.lifted;
  j["placed"] = o.placed;
  j["object"] = o.object;
  j["collisions"] = CollisionsJson(o.minor_collisions, o.major_collisions);
  j["collisions"]["total"] = o.collisions();
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : o.stages) {
    stages.push_back({{"name", s.name},
                      {"status", task::StatusName(s.status)},
                      {"reason", s.reason},
                      {"wall_s", s.wall_s},
                      {"sim_time_s", s.sim_time_s}});
  }
  j["stages"] = stages;
  j["rotate"] = o.rotate ? DriveOutcomeJson(*o.rotate) : nullptr;
  j["removal"] = o.removal ? PickOutcomeJson(*o.removal) : nullptr;
  j["pick"] = o.pick ? PickOutcomeJson(*o.pick) : nullptr;
  j["scene"] = TableSceneJson(o.scene, {});
  if (o.rescene) j["rescene"] = TableSceneJson(*o.rescene, {});
  j["sim_time_s"] = o.sim_time_s;
  j["wall_s"] = o.wall_s;
  return j;
}

}  // namespace tandem::app

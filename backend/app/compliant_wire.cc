// JSON of compliant outcomes (snake_case with unit suffixes).
#include <nlohmann/json.hpp>

#include "app/compliant_action.h"

namespace tandem::app {

std::string CompliantOutcomeToJson(const CompliantOutcome& o) {
  nlohmann::json j;
  j["action"] = o.action;
  j["status"] = o.status;
  j["success"] = o.success();
  j["reason"] = o.reason;
  j["object"] = o.object;
  j["lifted"] = o.lifted;
  j["in_bin"] = o.in_bin;
  j["object_moved_m"] = o.object_moved_m;
  j["contact_force_N"] = o.contact_force_N;
  j["contact_height_m"] = o.contact_height_m;
  j["peak_support_force_N"] = o.peak_support_force_N;
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& p : o.phases) {
    phases.push_back({{"name", p.name},
                      {"status", p.status},
                      {"reason", p.reason},
                      {"sim_time_s", p.sim_time_s},
                      {"peak_force_N", p.peak_force_N},
                      {"recovery", p.recovery}});
  }
  j["phases"] = phases;
  j["plan_ms"] = 1e3 * o.plan_s;
  j["sim_time_s"] = o.sim_time_s;
  j["wall_s"] = o.wall_s;
  return j.dump(2);
}

}  // namespace tandem::app

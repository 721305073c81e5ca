// JSON of the task module's outcomes (snake_case with unit suffixes): picks, drives and
// compliant actions, for the job routes, the CLI and the experiments' reports.
#include "app/wire_outcomes.h"

namespace tandem::app {

namespace {

nlohmann::json BaseJson(const planning::BasePose& b) {
  return {{"x_m", b.x_m}, {"y_m", b.y_m}, {"theta_rad", planning::WrapAngle(b.theta_rad)}};
}

nlohmann::json DriveJson(const task::DriveOutcome& d) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : d.contacts) {
    contacts.push_back({{"link", c.link}, {"body", c.body}, {"time_s", c.time_s}});
  }
  return {{"status", task::StatusName(d.status)},
          {"success", d.success()},
          {"reason", d.reason},
          {"method", d.method},
          {"target", BaseJson(d.target)},
          {"base", BaseJson(d.base)},
          {"distance_m", d.distance_m},
          {"turn_rad", d.turn_rad},
          {"grasps_reachable", d.grasps_reachable},
          {"contacts", contacts},
          {"plan_ms", 1e3 * d.plan_s},
          {"sim_time_s", d.sim_time_s},
          {"wall_s", d.wall_s}};
}

}  // namespace

nlohmann::json DriveOutcomeJson(const task::DriveOutcome& d) { return DriveJson(d); }

nlohmann::json CollisionsJson(const std::vector<task::MinorCollision>& minor,
                              const std::vector<std::string>& major) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : minor) {
    contacts.push_back(
        {{"link", c.link}, {"body", c.body}, {"stage", c.stage}, {"time_s", c.time_s}});
  }
  return {{"minor", minor.size()},
          {"major", major.size()},
          {"minor_contacts", contacts},
          {"major_objects", major}};
}

nlohmann::json PickOutcomeJson(const task::PickOutcome& o) {
  nlohmann::json j;
  j["object"] = o.object;
  j["model"] = o.model;
  j["status"] = task::StatusName(o.status);
  j["reason"] = o.reason;
  j["success"] = o.success();
  j["lifted"] = o.lifted;
  j["placed"] = o.placed;
  j["upright"] = o.upright;
  j["started_upright"] = o.started_upright;
  j["place_target_xy_m"] = {o.place_target_xy_W.x(), o.place_target_xy_W.y()};
  if (o.place_error_m >= 0) j["place_error_m"] = o.place_error_m;
  j["grasp"] = {{"index", o.grasp_index}, {"kind", o.grasp_kind}, {"tried", o.grasps_tried}};
  j["failed_attempts"] = o.failed_attempts;
  j["collisions"] = CollisionsJson(o.minor_collisions, o.major_collisions);
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : o.stages) {
    stages.push_back({{"name", s.name},
                      {"status", task::StatusName(s.status)},
                      {"reason", s.reason},
                      {"method", s.method},
                      {"plan_ms", 1e3 * s.plan_s},
                      {"execute_s", s.execute_s},
                      {"wall_ms", 1e3 * s.wall_s},
                      {"waypoints", s.waypoints},
                      {"object_xyz_m", {s.object_p_W.x(), s.object_p_W.y(), s.object_p_W.z()}}});
  }
  j["stages"] = stages;
  j["drove"] = o.drove;
  j["base"] = BaseJson(o.base);
  if (o.drive) j["drive"] = DriveJson(*o.drive);
  if (o.look) {
    j["look"] = {{"unknown_before", o.look->unknown_before},
                 {"unknown_after", o.look->unknown_after},
                 {"looked", o.look->looked}};
    if (o.look->looked || o.look->head.sim_time_s > 0) {
      j["look"]["head"] = {{"status", task::StatusName(o.look->head.status)},
                           {"pan_rad", o.look->head.pan_rad},
                           {"tilt_rad", o.look->head.tilt_rad},
                           {"sim_time_s", o.look->head.sim_time_s}};
    }
  }
  j["select_ms"] = 1e3 * o.select_s;
  j["sim_time_s"] = o.sim_time_s;
  j["wall_s"] = o.wall_s;
  return j;
}

nlohmann::json CompliantOutcomeJson(const task::CompliantOutcome& o) {
  nlohmann::json j;
  j["action"] = o.action;
  j["status"] = task::StatusName(o.status);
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
                      {"status", task::StatusName(p.status)},
                      {"reason", p.reason},
                      {"sim_time_s", p.sim_time_s},
                      {"peak_force_N", p.peak_force_N},
                      {"recovery", p.recovery}});
  }
  j["phases"] = phases;
  j["plan_ms"] = 1e3 * o.plan_s;
  j["sim_time_s"] = o.sim_time_s;
  j["wall_s"] = o.wall_s;
  return j;
}

nlohmann::json ClearingStateJson(const ClearingState& s) {
  nlohmann::json actions = nlohmann::json::array();
  for (const auto& a : s.actions) {
    actions.push_back({{"n", a.n},
                       {"facets_id", a.facets_id},
                       {"facet", a.facet},
                       {"facets_on_table", a.facets_on_table},
                       {"action", a.action},
                       {"job_id", a.job_id},
                       {"object", a.object},
                       {"status", a.status},
                       {"reason", a.reason},
                       {"time_s", a.time_s},
                       {"perception_ms", a.perception_ms},
                       {"sim_time_s", a.sim_time_s}});
  }
  return nlohmann::json{{"state", s.state},
                        {"message", s.message},
                        {"seq", s.seq},
                        {"actions", actions},
                        {"remaining_facets", s.remaining_facets},
                        {"facets_id", s.facets_id},
                        {"snapshot_id", s.snapshot_id},
                        {"elapsed_s", s.elapsed_s}};
}

}  // namespace tandem::app

#include "app/wire_world.h"

#include "app/wire_geometry.h"

namespace tandem::app {
namespace {

using nlohmann::json;

json SupportJson(const perception::PerceivedSupport& s) {
  json hull = json::array();
  for (const auto& p : s.hull_W) hull.push_back(Vector3Json(p));
  return {{"source", s.plane.source},
          {"normal", Vector3Json(s.plane.n_W)},
          {"offset_m", s.plane.d},
          {"height_m", s.height_m},
          {"centroid_m", Vector3Json(s.centroid_W)},
          {"extent_m", {s.extent_m.x(), s.extent_m.y()}},
          {"hull_m", hull},
          {"inliers", s.inliers},
          {"snapshot_id", s.snapshot_id}};
}

json ObjectJson(const perception::PerceivedObject& o) {
  return {{"id", o.id},
          {"model", o.model},
          {"xyz_m", Vector3Json(o.X_WO.translation())},
          {"fitness", o.fitness},
          {"snapshot_id", o.snapshot_id}};
}

}  // namespace

json PerceivedWorldJson(const Workstation::PerceivedWorld& w) {
  json supports = json::array(), objects = json::array();
  for (const auto& s : w.supports) supports.push_back(SupportJson(s));
  for (const auto& o : w.objects) objects.push_back(ObjectJson(o));
  json out = {{"supports", supports},
              {"objects", objects},
              {"occupancy",
               {{"voxel_m", w.voxel_m},
                {"occupied_voxels", w.occupied_voxels},
                {"known_voxels", w.known_voxels}}},
              {"snapshots", w.snapshots},
              {"last_update", nullptr}};
  if (w.last_update) {
    const auto& u = *w.last_update;
    out["last_update"] = {{"points", u.points},           {"self_filtered", u.self_filtered},
                          {"on_supports", u.on_supports}, {"on_objects", u.on_objects},
                          {"occupied", u.occupied},       {"support_found", u.support_found},
                          {"total_ms", u.total_ms}};
  }
  return out;
}

}  // namespace tandem::app

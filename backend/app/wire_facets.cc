// JSON of a facet set (paper 001, section 4): per facet its pixels, COG, axes, extents,
// heights and actions; the support plane and the detection's timings.
#include "app/wire_facets.h"

#include "app/wire_geometry.h"

namespace tandem::app {
namespace {

using nlohmann::json;

}  // namespace

nlohmann::json FacetSetJson(const perception::FacetSet& set) {
  const perception::FacetTimings& t = set.timings;
  json facets = json::array();
  for (const perception::Facet& f : set.facets) {
    json actions = json::array();
    for (const perception::FacetAction& a : f.actions)
      actions.push_back({{"kind", a.kind}, {"feasible", a.feasible}, {"reason", a.reason}});
    facets.push_back({{"id", f.id},
                      {"pixel_count", f.pixel_count},
                      {"point_count", f.points_W.size()},
                      {"bbox_px", {f.u_min, f.v_min, f.u_max, f.v_max}},
                      {"centroid_px", {f.centroid_px.x(), f.centroid_px.y()}},
                      {"cog_m", Vector3Json(f.cog_W)},
                      {"axes",
                       {Vector3Json(f.axes_W.col(0)), Vector3Json(f.axes_W.col(1)),
                        Vector3Json(f.axes_W.col(2))}},
                      {"extent_m", Vector3Json(f.extent_m)},
                      {"normal", Vector3Json(f.normal_W)},
                      {"cog_height_m", f.cog_height_m},
                      {"top_height_m", f.top_height_m},
                      {"grasp_width_m", f.grasp_width_m},
                      {"is_support", f.is_support},
                      {"actions", actions}});
  }
  json out = {
      {"support",
       {{"n", Vector3Json(set.support.n_W)}, {"d", set.support.d}, {"source", set.support.source}}},
      {"timings_ms",
       {{"edges", t.edges_ms},
        {"normals", t.normals_ms},
        {"overlay", t.overlay_ms},
        {"mean_shift", t.mean_shift_ms},
        {"regions", t.regions_ms},
        {"analysis", t.analysis_ms},
        {"total", t.total_ms()}}},
      {"facets", facets}};
  return out;
}

}  // namespace tandem::app

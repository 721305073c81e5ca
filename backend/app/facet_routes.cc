#include "app/facet_routes.h"

#include <cmath>
#include <string>

#include "app/route_names.h"
#include "app/wire_facets.h"
#include "app/wire_outcomes.h"
#include "common/image_io.h"

namespace tandem::app {
namespace {

json Px(const Eigen::Vector2d& p) {
  return {std::round(p.x() * 10) / 10, std::round(p.y() * 10) / 10};
}

std::shared_ptr<const FacetRecord> RecordOr404(const FacetService& svc, const Request& req) {
  const std::string& id = req.path_params.at("id");
  auto rec = svc.Find(id);
  if (!rec) throw HttpError(404, "not_found", "no facet set '" + id + "'", "id");
  return rec;
}

Response Png(const std::vector<uint8_t>& png) {
  Response r = Response::Bytes("image/png", std::string(png.begin(), png.end()));
  r.headers["Cache-Control"] = "max-age=3600";  // a facet set never changes
  return r;
}

FacetDetectOptions ParseOptions(const json& body) {
  FacetDetectOptions o;
  if (body.is_null()) return o;
  if (!body.is_object()) throw HttpError(400, "invalid_json", "the body must be a JSON object");
  if (const auto j = server::OptionalNumber(body, "depth_jump_m", 0.001, 1.0)) o.depth_jump_m = *j;
  if (const auto n = server::OptionalNumber(body, "min_facet_px", 1, 1e6)) {
    o.min_facet_px = static_cast<int>(*n);
  }
  if (body.contains("support_points_px") && !body["support_points_px"].is_null()) {
    const json& pts = body["support_points_px"];
    if (!pts.is_array() || pts.size() != 3) {
      throw HttpError(400, "invalid_field", "support_points_px must be three [u, v] pixels",
                      "support_points_px");
    }
    std::array<Eigen::Vector2i, 3> px;
    for (int i = 0; i < 3; ++i) {
      const json& p = pts[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        throw HttpError(400, "invalid_field", "support_points_px must be three [u, v] pixels",
                        "support_points_px");
      }
      px[i] = {static_cast<int>(std::lround(p[0].get<double>())),
               static_cast<int>(std::lround(p[1].get<double>()))};
    }
    o.support_points_px = px;
  }
  return o;
}

}  // namespace

json FacetRecordJson(const FacetRecord& rec) {
  // perception's document, plus what the page draws with: colors, image positions, objects.
  json out = FacetSetJson(rec.set);
  const Eigen::Isometry3d X_CW = rec.X_WC.inverse();
  auto project = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d p_C = X_CW * p_W;
    return p_C.z() > 1e-6 ? Px(rec.intrinsics.Project(p_C)) : json(nullptr);
  };
  json& facets = out["facets"];
  for (size_t i = 0; i < rec.set.facets.size(); ++i) {
    const perception::Facet& f = rec.set.facets[i];
    json axes_px = json::array();
    for (int k = 0; k < 3; ++k) axes_px.push_back(project(f.cog_W + 0.05 * f.axes_W.col(k)));
    const Eigen::Vector3i& c = rec.colors[i];
    facets[i]["color_rgb"] = {c.x(), c.y(), c.z()};
    facets[i]["cog_px"] = project(f.cog_W);
    facets[i]["axes_px"] = axes_px;
    facets[i]["object"] = rec.objects[i].empty() ? json(nullptr) : json(rec.objects[i]);
    facets[i]["in_work_area"] = rec.work_area_reasons[i].empty();
    facets[i]["work_area_reason"] = rec.work_area_reasons[i];
    facets[i]["finger_conflicts"] = rec.finger_conflicts[i];
    facets[i]["crowded_by"] = rec.crowded_by[i] == 0 ? json(nullptr) : json(rec.crowded_by[i]);
  }
  const std::string base = "/api/v1/facets/" + rec.id;
  out["id"] = rec.id;
  out["snapshot_id"] = rec.snapshot_id;
  out["width"] = rec.width;
  out["height"] = rec.height;
  out["images"] = {{"facets", base + "/facets.png"},   {"labels16", base + "/labels16.png"},
                   {"edges", base + "/edges.png"},     {"normals", base + "/normals.png"},
                   {"overlay", base + "/overlay.png"}, {"mean_shift", base + "/mean_shift.png"}};
  return out;
}

std::shared_ptr<FacetService> MakeFacetService(Workstation& ws) {
  FacetServiceParams p;
  perception::ReachCheck reach;
  // The support is the snapshot's own (RANSAC) or the operator's three points, never the
  // scene file's table (issue 12).
  if (!ws.replaying()) reach = MakeReachCheck(ws.scene(), ws.robot(), ws.joint_positions());
  return std::make_shared<FacetService>(
      [&ws](const std::string& id) { return ws.FindSnapshot(id); }, p, std::move(reach));
}

void RegisterFacetRoutes(server::HttpServer& srv, std::shared_ptr<FacetService> svc) {
  srv.Handle(Method::kPost, "/api/v1/snapshots/{id}/facets", [svc](const Request& req) {
    const json body = req.body.empty() ? json(nullptr) : req.JsonBody();
    const FacetDetectOptions options = ParseOptions(body);
    return Response::Json(FacetRecordJson(*svc->Detect(req.path_params.at("id"), options)), 201);
  });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}", [svc](const Request& req) {
    return Response::Json(FacetRecordJson(*RecordOr404(*svc, req)));
  });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}/facets.png",
             [svc](const Request& req) { return Png(EncodePng(RecordOr404(*svc, req)->colored)); });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}/labels16.png", [svc](const Request& req) {
    return Png(EncodePng16(RecordOr404(*svc, req)->images.labels));
  });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}/edges.png", [svc](const Request& req) {
    return Png(EncodePng(RecordOr404(*svc, req)->images.depth_edges));
  });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}/normals.png", [svc](const Request& req) {
    return Png(EncodePng(RecordOr404(*svc, req)->images.normals_rgb));
  });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}/overlay.png", [svc](const Request& req) {
    return Png(EncodePng(RecordOr404(*svc, req)->images.overlay));
  });
  srv.Handle(Method::kGet, "/api/v1/facets/{id}/mean_shift.png", [svc](const Request& req) {
    return Png(EncodePng(RecordOr404(*svc, req)->images.mean_shift));
  });
}

void RegisterClearingRoutes(server::HttpServer& srv, std::shared_ptr<ClearingTask> clearing) {
  auto doc = [](const ClearingState& s) { return ClearingStateJson(s); };
  srv.Handle(Method::kGet, "/api/v1/clearing",
             [clearing, doc](const Request&) { return Response::Json(doc(clearing->State())); });
  srv.Handle(Method::kPost, "/api/v1/clearing", [clearing, doc](const Request& req) {
    const json body = req.body.empty() ? json::object() : req.JsonBody();
    if (!body.is_object()) throw HttpError(400, "invalid_json", "the body must be a JSON object");
    ClearingParams p;
    if (const auto n = server::OptionalNumber(body, "max_actions", 1, 200)) {
      p.max_actions = static_cast<int>(*n);
    }
    if (const auto noise = server::OptionalBool(body, "noise")) p.noise = *noise;
    if (body.contains("mode") && !body["mode"].is_null() && body["mode"] != "auto") {
      throw HttpError(400, "invalid_field",
                      "mode must be \"auto\" (the operator's own sequence is the page's facet "
                      "menu)",
                      "mode");
    }
    return Response::Json(doc(clearing->Start(p)), 201);
  });
  srv.Handle(Method::kPost, "/api/v1/clearing/stop",
             [clearing, doc](const Request&) { return Response::Json(doc(clearing->Stop())); });
}

}  // namespace tandem::app

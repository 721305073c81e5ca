#include "app/api_routes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "app/facet_routes.h"
#include "app/job_routes.h"
#include "app/route_names.h"
#include "app/selection_fitter.h"
#include "app/selection_routes.h"
#include "app/service_http.h"
#include "app/voice_routes.h"
#include "app/wire_outcomes.h"
#include "app/wire_world.h"
#include "common/image_io.h"
#include "sensor/false_color.h"
#include "sensor/snapshot_io.h"
#include "server/json_error.h"

namespace tandem::app {
namespace {

const char* MaterialName(scene::Material m) {
  switch (m) {
    case scene::Material::kOpaque:
      return "opaque";
    case scene::Material::kTranslucent:
      return "translucent";
    case scene::Material::kTextured:
      return "textured";
  }
  return "opaque";
}

json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"xyz", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

json HeadJson(const HeadState& h) {
  if (!h.available) return nullptr;
  return {{"pan_rad", h.pan_rad},
          {"tilt_rad", h.tilt_rad},
          {"pan_limits_rad", {h.pan_lower_rad, h.pan_upper_rad}},
          {"tilt_limits_rad", {h.tilt_lower_rad, h.tilt_upper_rad}}};
}

json SnapshotUrls(const std::string& id, bool has_labels) {
  const std::string base = "/api/v1/snapshots/" + id;
  json urls = {{"color", base + "/color.jpg"},
               {"depth", base + "/depth.png"},
               {"depth16", base + "/depth16.png"},
               {"cloud", base + "/cloud.pcd"}};
  if (has_labels) urls["labels"] = base + "/labels.png";
  return urls;
}

json SummaryJson(const SnapshotSummary& s) {
  return {{"id", s.id},         {"time_unix_ms", s.time_unix_ms},
          {"width", s.width},   {"height", s.height},
          {"source", s.source}, {"urls", SnapshotUrls(s.id, s.source == "sim")}};
}

json SnapshotJson(const Snapshot& s) {
  json out = SummaryJson({s.id, s.time_unix_ms, s.source, s.intrinsics.width, s.intrinsics.height});
  out["urls"] = SnapshotUrls(s.id, s.labels.has_value());
  out["intrinsics"] = {{"fx_px", s.intrinsics.fx_px},
                       {"fy_px", s.intrinsics.fy_px},
                       {"cx_px", s.intrinsics.cx_px},
                       {"cy_px", s.intrinsics.cy_px}};
  out["X_WC"] = PoseJson(s.X_WC);
  out["valid_points"] = s.cloud_C.CountValid();
  return out;
}

std::shared_ptr<const Snapshot> SnapshotOr404(Workstation& ws, const Request& req) {
  const std::string& id = req.path_params.at("id");
  auto snap = ws.FindSnapshot(id);
  if (!snap) throw HttpError(404, "not_found", "no snapshot with id '" + id + "'", "id");
  return snap;
}

std::string ToString(const std::vector<uint8_t>& bytes) {
  return std::string(bytes.begin(), bytes.end());
}

std::optional<Eigen::Vector3d> ParseTarget(const Request& req) {
  const auto it = req.query.find("target");
  if (it == req.query.end()) return std::nullopt;
  Eigen::Vector3d t;
  if (std::sscanf(it->second.c_str(), "%lf,%lf,%lf", &t.x(), &t.y(), &t.z()) != 3 ||
      !t.allFinite()) {
    throw HttpError(400, "bad_request", "target must be 'x,y,z' in meters", "target");
  }
  return t;
}

void RegisterSnapshotRoutes(server::HttpServer& srv, Workstation& ws, server::EventHub& events) {
  srv.Handle(Method::kPost, "/api/v1/snapshots", [&ws, &events](const Request& req) {
    const json body = req.body.empty() ? json::object() : req.JsonBody();
    if (!body.is_object()) throw HttpError(400, "bad_request", "body must be a JSON object");
    const bool noise = server::OptionalBool(body, "noise").value_or(true);
    SnapshotTiming timing;
    const auto snap = ws.TakeSnapshot(noise, req.session_id, &timing);
    json out = SnapshotJson(*snap);
    out["timing_ms"] = {
        {"render", timing.capture.render_ms}, {"readback", timing.capture.readback_ms},
        {"noise", timing.capture.noise_ms},   {"cloud", timing.capture.cloud_ms},
        {"capture", timing.capture.total_ms}, {"persist", timing.persist_ms}};
    events.Publish("snapshot", SnapshotJson(*snap));
    return Response::Json(out, 201);
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots", [&ws](const Request& req) {
    const int limit = server::QueryInt(req, "limit", 50, 1, 1000);
    // `before`: a snapshot id; the page of `limit` taken before it (the first id of a page).
    std::optional<std::string> before;
    if (const auto it = req.query.find("before"); it != req.query.end() && !it->second.empty()) {
      before = it->second;
    }
    const auto page = ws.ListSnapshots(limit, before);
    if (!page) {
      throw HttpError(400, "invalid_field", "before: no snapshot with id '" + *before + "'",
                      "before");
    }
    json list = json::array();
    for (const auto& s : *page) list.push_back(SummaryJson(s));
    return Response::Json({{"snapshots", list}});
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}", [&ws](const Request& req) {
    return Response::Json(SnapshotJson(*SnapshotOr404(ws, req)));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/color.jpg", [&ws](const Request& req) {
    const int q = server::QueryInt(req, "quality", 90, 1, 100);
    return Response::Bytes("image/jpeg", ToString(EncodeJpeg(SnapshotOr404(ws, req)->color, q)));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/color.png", [&ws](const Request& req) {
    return Response::Bytes("image/png", ToString(EncodePng(SnapshotOr404(ws, req)->color)));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/depth.png", [&ws](const Request& req) {
    const auto s = SnapshotOr404(ws, req);
    // Without an explicit range, the snapshot's own valid depths span the colour map.
    const auto [valid_lo, valid_hi] = sensor::ValidDepthRange(s->depth_m);
    const double lo = server::QueryNumber(req, "min_m", valid_lo, 0, 100);
    const double hi = server::QueryNumber(req, "max_m", valid_hi, 0, 100);
    if (!(hi > lo))
      throw HttpError(400, "bad_request", "max_m must be greater than min_m", "max_m");
    return Response::Bytes("image/png",
                           ToString(EncodePng(sensor::FalseColorDepth(s->depth_m, lo, hi))));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/depth16.png", [&ws](const Request& req) {
    const auto s = SnapshotOr404(ws, req);
    return Response::Bytes("image/png",
                           ToString(EncodePng16(sensor::DepthToMillimetres(s->depth_m))));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/labels.png", [&ws](const Request& req) {
    const auto s = SnapshotOr404(ws, req);
    if (!s->labels) {
      throw HttpError(404, "not_found", "snapshot '" + s->id + "' has no labels (recorded source)",
                      "id");
    }
    return Response::Bytes("image/png", ToString(EncodePng(sensor::LabelColors(*s->labels))));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/cloud.pcd", [&ws](const Request& req) {
    return Response::Bytes("application/octet-stream",
                           ToString(sensor::EncodeCloudPcd(*SnapshotOr404(ws, req))));
  });
}

}  // namespace

json StateJson(const Workstation& ws, const RobotExecutor* ex) {
  const auto& sc = ws.scene();
  json objects = json::array();
  const auto poses = ws.object_poses();
  for (size_t i = 0; i < sc.objects.size(); ++i) {
    const auto& o = sc.objects[i];
    const Eigen::Vector3d p = poses[i].translation();
    const Eigen::Matrix3d R = poses[i].linear();
    objects.push_back({{"name", o.name},
                       {"label", o.label},
                       {"xyz_m", {p.x(), p.y(), p.z()}},
                       {"yaw_rad", std::atan2(R(1, 0), R(0, 0))},
                       {"rgba", {o.rgba[0], o.rgba[1], o.rgba[2], o.rgba[3]}},
                       {"material", MaterialName(o.material)}});
  }
  const auto q = ws.joint_positions();
  const std::vector<std::string> jog = ex != nullptr ? ex->JogJoints() : std::vector<std::string>{};
  json joints = json::array();
  for (const auto& j : ws.robot().joints()) {
    if (j.q_index < 0) continue;
    joints.push_back({{"name", j.name},
                      {"position", q[j.q_index]},
                      {"lower", j.lower},
                      {"upper", j.upper},
                      {"jog", std::find(jog.begin(), jog.end(), j.name) != jog.end()}});
  }
  const auto& k = ws.camera().intrinsics;
  const auto& t = sc.table;
  return {{"scene",
           {{"name", sc.name},
            {"table",
             {{"height_m", t.height_m},
              {"size_m", {t.size_m.x(), t.size_m.y()}},
              {"center_m",
               {t.X_WT.translation().x(), t.X_WT.translation().y(), t.X_WT.translation().z()}}}},
            {"objects", objects}}},
          {"robot",
           {{"name", ws.robot().name()},
            {"joints", joints},
            {"head", HeadJson(ws.head())},
            {"X_WC", PoseJson(ws.CameraPose())}}},
          {"camera",
           {{"width", k.width},
            {"height", k.height},
            {"fx_px", k.fx_px},
            {"fy_px", k.fy_px},
            {"cx_px", k.cx_px},
            {"cy_px", k.cy_px}}},
          {"source", ws.replaying() ? "recorded" : "sim"},
          {"robot_jobs", ex != nullptr},
          {"estop", ex != nullptr ? json({{"engaged", ex->estop_engaged()}}) : json(nullptr)},
          {"renderer", ws.renderer_description()}};
}

namespace {

// POST /api/v1/head: aims the head at look_at_m or sets pan_rad and tilt_rad; publishes "state".
void RegisterHeadRoute(server::HttpServer& srv, Workstation& ws, server::EventHub& events) {
  srv.Handle(Method::kPost, "/api/v1/head", [&ws, &events](const Request& req) {
    const json body = req.JsonBody();
    const HeadState now = ws.head();
    if (!now.available) throw HttpError(409, "no_head", "this robot has no pan/tilt head", "head");
    if (body.is_object() && body.contains("look_at_m") && !body["look_at_m"].is_null()) {
      const json& p = body["look_at_m"];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number()) {
        throw HttpError(400, "invalid_field", "look_at_m must be [x, y, z] in meters (world)",
                        "look_at_m");
      }
      Workstation::LookAtResult r;
      try {
        r = ws.LookAt({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
      } catch (const std::invalid_argument& e) {
        throw HttpError(422, "cannot_aim", e.what(), "look_at_m");
      }
      json head = HeadJson(r.head);
      events.Publish("state", {{"robot", {{"head", head}}}});
      head["aim"] = {{"status", r.status}, {"error_rad", r.error_rad}};
      return Response::Json(head);
    }
    const double pan = server::OptionalNumber(body, "pan_rad", now.pan_lower_rad, now.pan_upper_rad)
                           .value_or(now.pan_rad);
    const double tilt =
        server::OptionalNumber(body, "tilt_rad", now.tilt_lower_rad, now.tilt_upper_rad)
            .value_or(now.tilt_rad);
    const json head = HeadJson(ws.SetHead(pan, tilt));
    events.Publish("state", {{"robot", {{"head", head}}}});
    return Response::Json(head);
  });
}

// GET /api/v1/view.jpg: the orbit view, with a facet's axes when facets_id and facet are given.
void RegisterViewRoute(server::HttpServer& srv, Workstation& ws,
                       const std::shared_ptr<FacetService>& facets) {
  srv.Handle(Method::kGet, "/api/v1/view.jpg", [&ws, facets](const Request& req) {
    OrbitViewRequest v;
    v.azimuth_deg = server::QueryNumber(req, "azimuth_deg", v.azimuth_deg, -3600, 3600);
    v.elevation_deg = server::QueryNumber(req, "elevation_deg", v.elevation_deg, -89, 89);
    v.distance_m = server::QueryNumber(req, "distance_m", v.distance_m, 0.2, 20);
    v.width = server::QueryInt(req, "width", v.width, 64, 1920);
    v.height = server::QueryInt(req, "height", v.height, 48, 1440);
    v.jpeg_quality = server::QueryInt(req, "quality", v.jpeg_quality, 1, 100);
    v.target_W = ParseTarget(req);
    if (const auto it = req.query.find("facets_id"); it != req.query.end()) {
      const auto rec = facets->Find(it->second);
      if (!rec) throw HttpError(404, "not_found", "no facet set '" + it->second + "'", "facets_id");
      const int k = server::QueryInt(req, "facet", 0, 1, static_cast<int>(rec->set.facets.size()));
      if (k == 0)
        throw HttpError(400, "invalid_field", "facet (an id in the set) is required with facets_id",
                        "facet");
      const perception::Facet& f = rec->set.facets[k - 1];
      v.facet_axes = FacetAxesOverlay{f.cog_W, f.axes_W, 0.12};
    }
    v.robot_frames = server::QueryInt(req, "frames", 0, 0, 1) == 1;
    FrameTiming timing;
    Response r = Response::Bytes("image/jpeg", ToString(ws.RenderViewJpeg(v, &timing)));
    r.headers["Server-Timing"] = "render;dur=" + std::to_string(timing.render_ms) +
                                 ", readback;dur=" + std::to_string(timing.readback_ms) +
                                 ", encode;dur=" + std::to_string(timing.encode_ms);
    r.headers["Cache-Control"] = "no-store";
    return r;
  });
}

// The clearing task over `executor`, publishing each state (after its new snapshot) as events.
std::shared_ptr<ClearingTask> MakeClearingTask(Workstation& ws, server::EventHub& events,
                                               RobotExecutor& executor, FacetService& facets) {
  // The task's snapshots reach the page like the operator's, before the state naming them.
  auto last_snapshot = std::make_shared<std::string>();
  return std::make_shared<ClearingTask>(
      ws, executor, facets, [&events, &ws, last_snapshot](const ClearingState& s) {
        if (!s.snapshot_id.empty() && s.snapshot_id != *last_snapshot) {
          *last_snapshot = s.snapshot_id;
          if (const auto snap = ws.FindSnapshot(s.snapshot_id))
            events.Publish("snapshot", SnapshotJson(*snap));
        }
        events.Publish("clearing", ClearingStateJson(s));
      });
}

// GET /api/v1/events (SSE, "hello" with the state first) and GET /api/v1/live.mjpg.
void RegisterStreamRoutes(server::HttpServer& srv, Workstation& ws, server::EventHub& events,
                          LiveCameraSource& live, RobotExecutor* executor) {
  srv.Handle(Method::kGet, "/api/v1/events",
             server::EventStreamHandler(events, {}, [&ws, executor](const Request& req) {
               json hello = {{"server", "tandem 0.1"}, {"state", StateJson(ws, executor)}};
               if (req.session_id) hello["session"] = *req.session_id;
               return std::make_optional(std::make_pair(std::string("hello"), hello));
             }));
  srv.Handle(Method::kGet, "/api/v1/live.mjpg", server::MjpegHandler(live, {.max_fps = 20.0}));
}

}  // namespace

ApiServices RegisterApiRoutes(server::HttpServer& srv, Workstation& ws, server::EventHub& events,
                              LiveCameraSource& live, RobotExecutor* executor) {
  srv.SetErrorMapper(ServiceHttpError);
  ApiServices services;
  services.facets = MakeFacetService(ws);
  // What the robot perceived (issue 12): its world model after the snapshots taken.
  srv.Handle(Method::kGet, "/api/v1/world",
             [&ws](const Request&) { return Response::Json(PerceivedWorldJson(ws.Perceived())); });
  // The operator places a model by hand where the robot failed to fit it (an interactive
  // marker's job): {"model", "xyz_m": [x, y, z] (its frame origin, world), "yaw_rad"}.
  srv.Handle(Method::kPost, "/api/v1/world/objects", [&ws](const Request& req) {
    const json body = req.JsonBody();
    const std::string model = server::RequireString(body, "model");
    const json& xyz = body.contains("xyz_m") ? body["xyz_m"] : json();
    if (!xyz.is_array() || xyz.size() != 3 ||
        !std::all_of(xyz.begin(), xyz.end(), [](const json& v) {
          return v.is_number() && std::isfinite(v.get<double>()) && std::abs(v.get<double>()) <= 20;
        })) {
      throw HttpError(400, "invalid_field", "xyz_m must be [x, y, z], finite, within 20 m",
                      "xyz_m");
    }
    const double yaw = server::OptionalNumber(body, "yaw_rad", -10, 10).value_or(0.0);
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.translation() =
        Eigen::Vector3d(xyz[0].get<double>(), xyz[1].get<double>(), xyz[2].get<double>());
    X_WO.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const int id = ws.AddFit(model, X_WO, 1.0, "operator");  // ServiceError: unknown model
    json out = PerceivedWorldJson(ws.Perceived());
    out["id"] = id;
    return Response::Json(out, 201);
  });
  // The operator removes a wrong fit from it.
  srv.Handle(Method::kDelete, "/api/v1/world/objects/{id}", [&ws](const Request& req) {
    const std::string& text = req.path_params.at("id");
    int id = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
    if (ec != std::errc() || end != text.data() + text.size() || !ws.ForgetObject(id)) {
      throw HttpError(404, "not_found", "no perceived object '" + text + "'", "id");
    }
    return Response::Json(PerceivedWorldJson(ws.Perceived()));
  });
  srv.Handle(Method::kGet, "/api/v1/state",
             [&ws, executor](const Request&) { return Response::Json(StateJson(ws, executor)); });
  RegisterHeadRoute(srv, ws, events);
  RegisterViewRoute(srv, ws, services.facets);
  RegisterSnapshotRoutes(srv, ws, events);
  auto selections = RegisterSelectionRoutes(srv, ws, events, MakeSceneFitHook(ws));
  RegisterFacetRoutes(srv, services.facets);
  // Paper 002's table view and voice selection.
  RegisterVoiceRoutes(srv, std::make_shared<TableService>(ws), std::make_shared<VoiceEngine>());
  if (executor != nullptr) {
    RegisterJobRoutes(srv, ws, events, *executor, selections, services.facets);
    services.clearing = MakeClearingTask(ws, events, *executor, *services.facets);
    RegisterClearingRoutes(srv, services.clearing);
  }
  RegisterStreamRoutes(srv, ws, events, live, executor);
  return services;
}

}  // namespace tandem::app

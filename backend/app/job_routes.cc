#include "app/job_routes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "app/facet_routes.h"
#include "app/route_names.h"
#include "app/wire_fetch.h"
#include "app/wire_geometry.h"
#include "app/wire_outcomes.h"
#include "common/log.h"

namespace tandem::app {
namespace {

template <typename F>
Response Answer(F&& call, int status = 200) {
  return Response::Json(JobJson(call()), status);
}

/**
 * A compliant job (paper 001): {"facet": {"facets_id", "id"}, "action"} on a detected facet,
 * or {"pixel": {"snapshot_id", "u", "v"}, "action"} where the operator points ("act here").
 */
/**
 * The support a pixel's action stands on: the facet service's fixed one when set, else the
 * world model's support under the pixel's point (the largest whose hull it is over, 5 cm
 * grown). 409 "no_support" when the robot perceived none there.
 */
perception::SupportSurface SupportUnderPixel(Workstation& ws, const Snapshot& snap, int u, int v,
                                             const FacetService* facets) {
  if (facets->params().default_support) return *facets->params().default_support;
  const float d = snap.depth_m.at(u, v);
  const perception::PerceivedSupport* best = nullptr;
  const Workstation::PerceivedWorld seen = ws.Perceived();
  if (d > 0 && std::isfinite(d)) {
    const Eigen::Vector3d p = snap.X_WC * snap.intrinsics.Backproject(u, v, d);
    for (const auto& s : seen.supports) {
      if (s.plane.Height(p) > -0.02 && s.OverHull(p, 0.05) &&
          (!best || s.inliers > best->inliers)) {
        best = &s;
      }
    }
  }
  if (!best) {
    throw HttpError(409, "no_support",
                    "the robot perceived no support under pixel (" + std::to_string(u) + ", " +
                        std::to_string(v) +
                        "): take a snapshot that shows the table, or mark it "
                        "with three points (facets' support_points_px)",
                    "pixel");
  }
  return best->plane;
}

JobRequest ParseCompliantJob(const json& body, Workstation& ws, FacetService* facets) {
  if (facets == nullptr)
    throw HttpError(400, "invalid_field", "facets are not served here", "facet");
  const bool has_facet = body.contains("facet") && !body["facet"].is_null();
  if (has_facet == (body.contains("pixel") && !body["pixel"].is_null())) {
    throw HttpError(400, "invalid_field", "give exactly one of facet and pixel", "facet");
  }
  const std::string action = server::RequireString(body, "action");
  JobRequest r;
  if (has_facet) {
    const json& f = body["facet"];
    if (!f.is_object()) {
      throw HttpError(400, "invalid_field", "facet must be {\"facets_id\", \"id\"}", "facet");
    }
    const std::string id = server::RequireString(f, "facets_id");
    const auto rec = facets->Find(id);
    if (!rec) throw HttpError(404, "not_found", "no facet set '" + id + "'", "facet.facets_id");
    const int k = server::RequireInt(f, "id", "facet.id", 1, 65535);
    r.compliant = RequestForFacet(*rec, k, action, BinDropPoint(ws.scene()));
    r.facets_id = id;
    r.facet = k;
  } else {
    const json& px = body["pixel"];
    if (!px.is_object()) {
      throw HttpError(400, "invalid_field", "pixel must be {\"snapshot_id\", \"u\", \"v\"}",
                      "pixel");
    }
    const std::string id = server::RequireString(px, "snapshot_id");
    const auto snap = facets->FindSnapshot(id);
    if (!snap) throw HttpError(404, "not_found", "no snapshot '" + id + "'", "pixel.snapshot_id");
    const int u = server::RequireInt(px, "u", "pixel.u", 0, snap->depth_m.width() - 1);
    const int v = server::RequireInt(px, "v", "pixel.v", 0, snap->depth_m.height() - 1);
    r.compliant = RequestForPixel(*snap, u, v, action, SupportUnderPixel(ws, *snap, u, v, facets),
                                  BinDropPoint(ws.scene()));
  }
  r.origin = r.compliant->origin;
  r.planning = ws.PlanningWorldNow();  // its motions plan on what the robot perceived
  // The page asks for the preview (issue 9, item 5); API callers that leave it out get the
  // action at once, as before.
  r.confirm_first = server::OptionalBool(body, "confirm_first").value_or(false);
  if (body.contains("origin") && body["origin"].is_string()) r.origin = body["origin"];
  return r;
}

/**
 * A recovery motion (issue 9, item 6): {"motion": {"kind": "home"}}, {"kind": "gripper",
 * "open": bool}, {"kind": "jog", "joint": name, "delta_rad": number}. Runs at once.
 */
JobRequest ParseMotionFields(const json& body, const RobotExecutor& ex) {
  const json& m = body["motion"];
  if (!m.is_object()) {
    throw HttpError(400, "invalid_field",
                    "motion must be {\"kind\": \"home\" | \"gripper\" | \"jog\", ...}", "motion");
  }
  const std::string kind = server::RequireString(m, "kind");
  JobRequest r;
  r.motion.emplace();
  if (kind == "home") {
    r.motion->kind = MotionRequest::Kind::kHome;
  } else if (kind == "gripper") {
    r.motion->kind = MotionRequest::Kind::kGripper;
    const auto open = server::OptionalBool(m, "open");
    if (!open)
      throw HttpError(400, "invalid_field", "motion.open must be true or false", "motion.open");
    r.motion->open = *open;
  } else if (kind == "jog") {
    r.motion->kind = MotionRequest::Kind::kJog;
    r.motion->joint = server::RequireString(m, "joint");
    const auto joints = ex.JogJoints();
    if (std::find(joints.begin(), joints.end(), r.motion->joint) == joints.end()) {
      std::string names;
      for (const auto& n : joints) names += (names.empty() ? "" : ", ") + n;
      throw HttpError(
          400, "invalid_field",
          "motion.joint: '" + r.motion->joint + "' cannot be jogged (joints: " + names + ")",
          "motion.joint");
    }
    const auto d = server::OptionalNumber(m, "delta_rad", -0.5, 0.5);
    if (!d || *d == 0) {
      throw HttpError(400, "invalid_field",
                      "motion.delta_rad must be a non-zero number in [-0.5, 0.5]",
                      "motion.delta_rad");
    }
    r.motion->delta = *d;
  } else {
    throw HttpError(400, "invalid_field",
                    "motion.kind: '" + kind + "' is not one of home, gripper, jog", "motion.kind");
  }
  r.origin = "motion";
  if (body.contains("origin") && body["origin"].is_string()) r.origin = body["origin"];
  return r;
}

JobRequest ParseMotionJob(const json& body, const RobotExecutor& ex) {
  try {
    return ParseMotionFields(body, ex);
  } catch (const HttpError& e) {
    // Name the nested field ("motion.joint"), as the page shows it.
    const std::string f = e.field().value_or("");
    if (f.empty() || f.rfind("motion", 0) == 0) throw;
    throw HttpError(e.status(), e.code(), "motion." + std::string(e.what()), "motion." + f);
  }
}

// The pick of body's "selection_id": the scene object its fit stands for, at the fitted pose,
// origin the selection's id. Returns the largest grasp index the fit offers.
int PickFromSelection(const json& body, Workstation& ws, SelectionService* selections,
                      JobRequest& r) {
  if (selections == nullptr) {
    throw HttpError(400, "invalid_field", "selections are not served here", "selection_id");
  }
  const std::string id = server::RequireString(body, "selection_id");
  std::optional<SelectionResult> sel;
  try {
    sel = selections->Get(id);
  } catch (const ServiceError&) {
    throw HttpError(404, "not_found", "no selection '" + id + "'", "selection_id");
  }
  if (!sel->fit || sel->fit->status == "pending") {
    throw HttpError(409, "fit_pending",
                    "selection " + id +
                        " has no fitted model yet: wait for its selection_fit "
                        "event",
                    "selection_id");
  }
  if (sel->fit->status != "ok") {
    throw HttpError(
        409, "no_fit",
        "selection " + id + " fits no model (" + sel->fit->status + ": " + sel->fit->message + ")",
        "selection_id");
  }
  // The fit joins the world model; the pick plans on that alone (issue 12).
  const Workstation::PerceivedTarget target =
      ws.PerceiveFit(sel->fit->model, sel->fit->X_WO, sel->fit->fitness, sel->snapshot_id);
  r.pick.perceived_object = target.id;
  r.pick.single_attempt = true;  // paper 000: after a failure the operator selects again
  r.model = sel->fit->model;     // what the robot believes it picks; the judge names it
  r.planning = target.world;
  r.origin = id;
  return static_cast<int>(sel->fit->grasps.size()) - 1;
}

// place_xy_m, [x, y] on the table's top (m, world); 400 "invalid_field" otherwise.
Eigen::Vector2d PlaceOnTable(const json& p, const Workstation& ws) {
  const auto& t = ws.scene().table;
  const Eigen::Vector3d c = t.X_WT.translation();
  const double hx = 0.5 * t.size_m.x(), hy = 0.5 * t.size_m.y();
  if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
    throw HttpError(400, "invalid_field", "place_xy_m must be [x, y] in meters", "place_xy_m");
  }
  const double x = p[0].get<double>(), y = p[1].get<double>();
  // The table's top in the world (axis-aligned tables; the scene file's convention).
  if (!(std::abs(x - c.x()) <= hx && std::abs(y - c.y()) <= hy)) {
    throw HttpError(400, "invalid_field",
                    "place_xy_m must lie on the table: x in [" + std::to_string(c.x() - hx) + ", " +
                        std::to_string(c.x() + hx) + "], y in [" + std::to_string(c.y() - hy) +
                        ", " + std::to_string(c.y() + hy) + "]",
                    "place_xy_m");
  }
  return Eigen::Vector2d(x, y);
}

/** An object named as the operator says it ("back red bottle"); 400 naming `field` if not. */
task::ObjectQuery QueryField(const json& f, const std::string& field) {
  if (!f.is_string()) {
    throw HttpError(400, "invalid_field", field + " must be a string such as \"back red bottle\"",
                    field);
  }
  std::string error;
  const auto q = task::ParseObjectQuery(f.get<std::string>(), &error);
  if (!q) throw HttpError(400, "invalid_field", field + ": " + error, field);
  return *q;
}

/**
 * Paper 002's fetch: {"fetch": {"target": "back red bottle", "behind": "front green box"
 * (optional: what hides it, strategy 3), "strategy": 1|2|3 (optional: eq. (1) chooses)}}.
 */
JobRequest ParseFetchJob(const json& body) {
  const json& f = body["fetch"];
  if (!f.is_object()) {
    throw HttpError(400, "invalid_field", "fetch must be {\"target\", \"behind\"?, \"strategy\"?}",
                    "fetch");
  }
  if (!f.contains("target")) {
    throw HttpError(400, "missing_field", "fetch.target is required (\"back red bottle\")",
                    "fetch.target");
  }
  JobRequest r;
  r.fetch = task::FetchRequest{};
  r.fetch->target = QueryField(f["target"], "fetch.target");
  if (f.contains("behind") && !f["behind"].is_null()) {
    r.fetch->behind = QueryField(f["behind"], "fetch.behind");
  }
  if (f.contains("strategy") && !f["strategy"].is_null()) {
    r.fetch->strategy = server::RequireInt(f, "strategy", "fetch.strategy", 1, 3);
  }
  r.origin = "fetch";
  if (body.contains("origin") && body["origin"].is_string()) r.origin = body["origin"];
  return r;
}

/**
 * The job a POST /api/v1/jobs body asks for: {"perceived_object"} (an object of the world
 * model, GET /api/v1/world) or {"selection_id"} (its fit joins the world model), optional "grasp"
 * (index into the object's grasps, best first), "place_xy_m" [x, y] on the table, "confirm_first"
 * (default true), "origin"; or {"motion"}, a compliant action, or {"fetch"} (paper 002).
 */
JobRequest ParseJob(const json& body, Workstation& ws, SelectionService* selections,
                    FacetService* facets, const RobotExecutor& ex) {
  if (!body.is_object()) throw HttpError(400, "invalid_json", "the body must be a JSON object");
  if (body.contains("motion")) return ParseMotionJob(body, ex);
  if (body.contains("fetch")) return ParseFetchJob(body);
  if (body.contains("facet") || body.contains("pixel") || body.contains("action"))
    return ParseCompliantJob(body, ws, facets);
  JobRequest r;
  const bool has_object = body.contains("perceived_object") && !body["perceived_object"].is_null();
  const bool has_selection = body.contains("selection_id") && !body["selection_id"].is_null();
  if (has_object == has_selection) {
    throw HttpError(400, "invalid_field",
                    "give exactly one of perceived_object (an object id of GET /api/v1/world) "
                    "and selection_id",
                    "perceived_object");
  }
  std::optional<int> max_grasp;
  if (has_object) {
    const int id = server::RequireInt(body, "perceived_object", "perceived_object", 0, 1 << 30);
    r.planning = ws.PlanningWorldNow();
    const int k = r.planning->FindId(id);
    if (k < 0) {
      throw HttpError(404, "not_found",
                      "no perceived object " + std::to_string(id) +
                          " with a model in the world model (GET /api/v1/world)",
                      "perceived_object");
    }
    r.pick.perceived_object = id;
    r.model = r.planning->models[k];
    max_grasp = static_cast<int>(r.planning->grasps_O[k].size()) - 1;
  } else {
    max_grasp = PickFromSelection(body, ws, selections, r);
  }
  if (const auto g = server::OptionalNumber(body, "grasp", 0, max_grasp.value_or(100000))) {
    if (*g != std::floor(*g))
      throw HttpError(400, "invalid_field", "grasp must be an integer", "grasp");
    r.pick.grasp_index = static_cast<int>(*g);
  }
  if (body.contains("place_xy_m") && !body["place_xy_m"].is_null()) {
    r.pick.place_xy_W = PlaceOnTable(body["place_xy_m"], ws);
  }
  r.confirm_first = server::OptionalBool(body, "confirm_first").value_or(true);
  // Out of the arm's reach from where the base stands (the back row): drive there first.
  r.pick.drive_if_needed = server::OptionalBool(body, "drive").value_or(true);
  if (body.contains("origin") && body["origin"].is_string()) r.origin = body["origin"];
  return r;
}

const std::string& Id(const Request& req) { return req.path_params.at("id"); }

json EStopJson(const RobotExecutor& ex) { return {{"engaged", ex.estop_engaged()}}; }

/**
 * The reason of a POST /estop: its body's "reason" when the body is a JSON object with a
 * string there (whatever the content type), else the page's default. Printable ASCII only (other
 * bytes become '?'), 200 characters at most. Never throws.
 */
std::string EStopReason(const std::string& body) {
  std::string reason = "e-stop from the operator page";
  try {
    const json j = json::parse(body, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("reason") && j["reason"].is_string()) {
      std::string r = j["reason"].get<std::string>().substr(0, 200);
      for (char& c : r)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
      if (!r.empty()) reason = r;
    }
  } catch (...) {  // NOLINT(bugprone-empty-catch): the default reason stands
  }
  return reason;
}

json PreviewJson(const PickPreview& pv) {
  json path = json::array();
  for (const auto& q : pv.tool_path_W) path.push_back(Vector3Json(q));
  return {{"status", StatusName(pv.status)},
          {"reason", pv.reason},
          {"grasp_index", pv.grasp_index},
          {"grasp_kind", pv.grasp_kind},
          {"grasps_tried", pv.grasps_tried},
          {"drive_first", pv.drive_first},
          {"grasp_xyz_m", Vector3Json(pv.X_WG.translation())},
          {"tool_path_m", path},
          {"plan_ms", 1e3 * pv.plan_s}};
}

json MotionJson(const MotionRequest& m) {
  json out = {{"kind", MotionKindName(m.kind)}};
  if (m.kind == MotionRequest::Kind::kGripper) out["open"] = m.open;
  if (m.kind == MotionRequest::Kind::kJog) {
    out["joint"] = m.joint;
    out["delta_rad"] = m.delta;
  }
  return out;
}

json MotionOutcomeJson(const MotionOutcome& o) {
  return {{"status", StatusName(o.status)},
          {"success", o.success()},
          {"reason", o.reason},
          {"kind", o.kind},
          {"moved", o.moved},
          {"plan_ms", 1e3 * o.plan_s},
          {"sim_time_s", o.sim_time_s},
          {"wall_s", o.wall_s}};
}

}  // namespace

json JobJson(const JobInfo& j) {
  json out = {{"id", j.id},
              {"kind", JobKindName(j.request)},
              {"state", JobStateName(j.state)},
              {"seq", j.seq},
              {"stages", j.stages},
              {"stage", j.stage},
              {"failed_stage", j.failed_stage},
              {"recovery_stage", j.recovery_stage},
              {"recovered", j.recovered},
              {"progress", j.progress},
              {"sim_time_s", j.sim_time_s},
              {"message", j.message},
              {"origin", j.request.origin},
              {"confirm_first", j.request.confirm_first && !j.request.motion},
              {"created_unix_ms", j.created_unix_ms},
              {"started_unix_ms", j.started_unix_ms},
              {"finished_unix_ms", j.finished_unix_ms},
              {"preview", j.preview ? PreviewJson(*j.preview) : json(nullptr)},
              {"outcome", nullptr},
              {"motion", nullptr}};
  if (j.request.motion) {
    out["object"] = "";
    out["motion"] = MotionJson(*j.request.motion);
    if (j.motion_outcome) out["outcome"] = MotionOutcomeJson(*j.motion_outcome);
    return out;
  }
  if (j.request.fetch) {
    const task::FetchRequest& f = *j.request.fetch;
    out["object"] = j.fetch_outcome ? j.fetch_outcome->object : "";
    out["fetch"] = {{"target", f.target.Describe()},
                    {"behind", f.behind ? json(f.behind->Describe()) : json(nullptr)},
                    {"strategy", f.strategy ? json(*f.strategy) : json(nullptr)}};
    if (j.fetch_outcome) out["outcome"] = FetchOutcomeJson(*j.fetch_outcome);
    return out;
  }
  if (j.request.compliant) {
    const CompliantRequest& c = *j.request.compliant;
    out["action"] = c.action;
    out["object"] = j.compliant_outcome ? j.compliant_outcome->object : "";
    out["target_m"] = Vector3Json(c.target_W);
    out["facet"] = j.request.facets_id.empty()
                       ? json(nullptr)
                       : json({{"facets_id", j.request.facets_id}, {"id", j.request.facet}});
    if (j.compliant_outcome) {
      out["outcome"] = CompliantOutcomeJson(*j.compliant_outcome);
    }
    return out;
  }
  const PickRequest& p = j.request.pick;
  out["object"] = j.request.model;
  out["fitted"] = true;
  out["perceived_object"] = p.perceived_object ? json(*p.perceived_object) : json(nullptr);
  out["grasp"] = p.grasp_index ? json(*p.grasp_index) : json(nullptr);
  out["place_xy_m"] = p.place_xy_W ? json({p.place_xy_W->x(), p.place_xy_W->y()}) : json(nullptr);
  if (j.outcome) out["outcome"] = PickOutcomeJson(*j.outcome);
  return out;
}

RobotExecutor::JobCallback MakeJobPublisher(server::EventHub& events, Workstation& ws,
                                            std::shared_ptr<JobRecorder> recorder) {
  return [&events, &ws, recorder](const JobInfo& j) {
    if (j.state == JobState::kAwaitingConfirmation && j.preview && j.preview->ok()) {
      ws.SetPlanOverlay(PlanOverlay{j.preview->tool_path_W, j.preview->q_grasp});
    } else if (j.state == JobState::kRunning && j.preview && j.preview->ok()) {
      // The path the arm executes stays in view; the ghost arm gives way to the real one.
      ws.SetPlanOverlay(PlanOverlay{j.preview->tool_path_W, {}});
    } else if (j.state != JobState::kQueued && j.state != JobState::kPlanning) {
      ws.SetPlanOverlay(std::nullopt);
    }
    // A perceived object the robot put down is where it believes it put it.
    if (IsTerminal(j.state) && j.request.pick.perceived_object && j.outcome &&
        j.outcome->X_WO_released) {
      ws.MoveObject(*j.request.pick.perceived_object, *j.outcome->X_WO_released);
    }
    const json doc = JobJson(j);
    events.Publish("job", doc);
    if (recorder && IsTerminal(j.state)) {
      JobRecord r;
      r.job_id = j.id;
      r.created_unix_ms = j.created_unix_ms;
      r.finished_unix_ms = j.finished_unix_ms;
      r.object = j.request.compliant
                     ? (j.compliant_outcome ? j.compliant_outcome->object : std::string())
                     : j.request.model;
      r.origin = j.request.origin;
      r.state = JobStateName(j.state);
      if (j.outcome) {
        r.status = StatusName(j.outcome->status);
        r.lifted = j.outcome->lifted;
        r.placed = j.outcome->placed;
        r.minor_collisions = static_cast<int>(j.outcome->minor_collisions.size());
        r.major_collisions = static_cast<int>(j.outcome->major_collisions.size());
      }
      if (j.motion_outcome) r.status = StatusName(j.motion_outcome->status);
      if (j.compliant_outcome) {
        r.status = StatusName(j.compliant_outcome->status);
        r.lifted = j.compliant_outcome->lifted;
        r.placed = j.compliant_outcome->in_bin;
      }
      r.job_json = doc.dump();
      try {
        recorder->Record(r);
      } catch (const std::exception& e) {
        TANDEM_LOG(kError, "job " << j.id << " not recorded: " << e.what());
      }
    }
  };
}

task::LookHooks MakeLookHooks(Workstation& ws) {
  task::LookHooks hooks;
  hooks.unknown_fraction = [&ws](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return ws.UnknownFraction(lo, hi);
  };
  hooks.look = [&ws](const std::vector<double>&) -> std::optional<task::PlanningWorld> {
    ws.TakeSnapshot(/*noise=*/true, std::nullopt);  // from the state the executor published
    return *ws.PlanningWorldNow();
  };
  return hooks;
}

task::FrameSource MakeFrames(Workstation& ws) {
  return [&ws](const std::vector<double>&) -> std::optional<Snapshot> {
    const auto snap = ws.TakeSnapshot(/*noise=*/true, std::nullopt);
    if (!snap) return std::nullopt;
    return *snap;
  };
}

RobotExecutor::WorldCallback MakeWorldSync(Workstation& ws) {
  return [&ws](const WorldState& w) { ws.SetWorldState(w.q, w.X_WO); };
}

void RegisterJobRoutes(server::HttpServer& srv, Workstation& ws, server::EventHub& events,
                       RobotExecutor& ex, std::shared_ptr<SelectionService> selections,
                       std::shared_ptr<FacetService> facets) {
  srv.Handle(Method::kPost, "/api/v1/jobs", [&ws, &ex, selections, facets](const Request& req) {
    const JobRequest r = ParseJob(req.JsonBody(), ws, selections.get(), facets.get(), ex);
    return Answer([&] { return ex.Submit(r); }, 201);
  });
  srv.Handle(Method::kGet, "/api/v1/jobs", [&ex](const Request&) {
    json jobs = json::array();
    for (const auto& j : ex.List()) jobs.push_back(JobJson(j));
    return Response::Json({{"jobs", jobs}, {"estop", EStopJson(ex)}});
  });
  srv.Handle(Method::kGet, "/api/v1/jobs/{id}", [&ex](const Request& req) {
    const auto j = ex.Find(Id(req));
    if (!j) throw HttpError(404, "not_found", "no job '" + Id(req) + "'", "id");
    return Response::Json(JobJson(*j));
  });
  srv.Handle(Method::kPost, "/api/v1/jobs/{id}/confirm",
             [&ex](const Request& req) { return Answer([&] { return ex.Confirm(Id(req)); }); });
  srv.Handle(Method::kPost, "/api/v1/jobs/{id}/cancel",
             [&ex](const Request& req) { return Answer([&] { return ex.Cancel(Id(req)); }); });
  srv.Handle(Method::kGet, "/api/v1/estop",
             [&ex](const Request&) { return Response::Json(EStopJson(ex)); });
  // Any authenticated POST engages, whatever its body (issue 10, item 1): the body only
  // lends the reason, when it can; nothing in it can be refused.
  srv.Handle(Method::kPost, "/api/v1/estop", [&ex, &events](const Request& req) {
    const std::string reason = EStopReason(req.body);
    ex.EngageEStop(reason);
    events.Publish("estop", {{"engaged", true}, {"reason", reason}});
    return Response::Json(EStopJson(ex));
  });
  srv.Handle(Method::kPost, "/api/v1/estop/release", [&ex, &events](const Request&) {
    ex.ReleaseEStop();
    events.Publish("estop", {{"engaged", false}, {"reason", ""}});
    return Response::Json(EStopJson(ex));
  });
}

}  // namespace tandem::app

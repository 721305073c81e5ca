#include "app/selection_routes.h"

#include <memory>
#include <string>

#include "app/route_names.h"
#include "app/selection_service.h"
#include "app/selection_wire.h"
#include "common/image_io.h"
#include "common/log.h"

namespace tandem::app {
namespace {

json BboxJson(const std::optional<perception::PixelRect>& bbox) {
  return bbox ? RectJson(*bbox) : json(nullptr);
}

// The answer of every selection route; `with_strokes` adds the strokes (GET and start).
json SelectionJson(const SelectionResult& r, bool with_strokes) {
  json out = {{"id", r.id},
              {"snapshot_id", r.snapshot_id},
              {"revision", r.revision},
              {"operation", r.operation},
              {"rect", RectJson(r.rect)},
              {"mode", ModeName(r.mode)},
              {"stroke_count", r.strokes.size()},
              {"can_undo", r.can_undo},
              {"can_redo", r.can_redo},
              {"status", StatusName(r.status)},
              {"area_px", r.area_px},
              {"bbox", BboxJson(r.bbox)},
              {"outline", OutlineJson(*r.outline)},
              {"outline_truncated", r.outline->truncated},
              {"mask_url", "/api/v1/selections/" + r.id + "/mask.png"},
              {"refined", r.stats.refined},
              {"iterations", r.stats.iterations},
              {"from_history", r.from_history},
              {"polishing", r.polishing},
              {"polished", r.polished},
              {"timing_ms", TimingJson(r.timing, r.stats)},
              {"fit", FitJson(r.fit)}};
  if (with_strokes) out["strokes"] = StrokesJson(r.strokes);
  return out;
}

// Runs a service call and answers its selection (a ServiceError maps to HTTP in the server).
template <typename F>
Response Answer(F&& call, int status = 200, bool with_strokes = false) {
  return Response::Json(SelectionJson(call(), with_strokes), status);
}

const std::string& Id(const Request& req) { return req.path_params.at("id"); }

json Field(const json& body, const char* name) {
  const auto it = body.find(name);
  return it == body.end() ? json(nullptr) : *it;
}

void RegisterEditRoutes(server::HttpServer& srv, const std::shared_ptr<SelectionService>& svc) {
  const SelectionLimits limits;
  srv.Handle(Method::kPost, "/api/v1/selections/{id}/strokes", [svc, limits](const Request& req) {
    const json body = req.JsonBody();
    return Answer([&] { return svc->AddStroke(Id(req), ParseStroke(body, "", limits)); });
  });
  srv.Handle(Method::kPost, "/api/v1/selections/{id}/undo",
             [svc](const Request& req) { return Answer([&] { return svc->Undo(Id(req)); }); });
  srv.Handle(Method::kPost, "/api/v1/selections/{id}/redo",
             [svc](const Request& req) { return Answer([&] { return svc->Redo(Id(req)); }); });
  srv.Handle(Method::kPost, "/api/v1/selections/{id}/clear", [svc](const Request& req) {
    return Answer([&] { return svc->ClearStrokes(Id(req)); });
  });
  const server::Handler set_mode = [svc](const Request& req) {
    const json body = req.JsonBody();
    return Answer([&] { return svc->SetMode(Id(req), ParseMode(Field(body, "mode"), "mode")); });
  };
  srv.Handle(Method::kPost, "/api/v1/selections/{id}/mode", set_mode);
  srv.Handle(Method::kPatch, "/api/v1/selections/{id}/mode", set_mode);
}

void RegisterReadRoutes(server::HttpServer& srv, const std::shared_ptr<SelectionService>& svc,
                        Workstation& ws) {
  srv.Handle(Method::kGet, "/api/v1/selections/{id}", [svc](const Request& req) {
    return Answer([&] { return svc->Get(Id(req)); }, 200, true);
  });
  srv.Handle(Method::kGet, "/api/v1/selections/{id}/mask.png", [svc](const Request& req) {
    const std::vector<uint8_t> png = EncodePng(*svc->Get(Id(req)).mask);
    Response r = Response::Bytes("image/png", std::string(png.begin(), png.end()));
    r.headers["Cache-Control"] = "no-store";
    return r;
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/labels16.png", [&ws](const Request& req) {
    const auto snap = ws.FindSnapshot(Id(req));
    if (!snap) throw HttpError(404, "not_found", "no snapshot with id '" + Id(req) + "'", "id");
    if (!snap->labels) {
      throw HttpError(404, "not_found",
                      "snapshot '" + snap->id + "' has no labels (recorded source)", "id");
    }
    const auto png = EncodePng16(*snap->labels);
    return Response::Bytes("image/png", std::string(png.begin(), png.end()));
  });
}

json FitEventJson(const SelectionFitEvent& e) {
  return {{"id", e.id},
          {"snapshot_id", e.snapshot_id},
          {"revision", e.revision},
          {"fit", FitJson(e.fit)}};
}

}  // namespace

std::shared_ptr<SelectionService> RegisterSelectionRoutes(server::HttpServer& srv, Workstation& ws,
                                                          server::EventHub& events, FitHook fit) {
  SelectionServiceParams params;
  if (ws.store() != nullptr) params.record_dir = ws.store()->data_dir();
  // Shared by the handlers, which the server keeps until it is destroyed.
  auto svc = std::make_shared<SelectionService>(
      [&ws](const std::string& id) { return ws.FindSnapshot(id); }, params, std::move(fit),
      [&events, &ws](const SelectionFitEvent& e) {
        // A fit joins what the robot perceived (GET /api/v1/world) as soon as it arrives.
        if (e.fit && e.fit->status == "ok") {
          try {
            ws.AddFit(e.fit->model, e.fit->X_WO, e.fit->fitness, e.snapshot_id);
          } catch (const std::exception& ex) {
            TANDEM_LOG(kWarning,
                       "selection " << e.id << ": fit not added to the world model: " << ex.what());
          }
        }
        events.Publish("selection_fit", FitEventJson(e));
      },
      // A refinement's polish (its model iterations after the answer): the page redraws.
      [&events](const SelectionResult& r) {
        events.Publish("selection_polished", SelectionJson(r, false));
      });
  srv.Handle(Method::kPost, "/api/v1/snapshots/{id}/selections", [svc](const Request& req) {
    const json body = req.JsonBody();
    const SelectionLimits limits;
    return Answer(
        [&] {
          const json mode = Field(body, "mode");
          return svc->Start(
              Id(req), ParseRect(Field(body, "rect"), "rect"),
              mode.is_null() ? std::nullopt : std::make_optional(ParseMode(mode, "mode")),
              ParseStrokes(Field(body, "strokes"), "strokes", limits));
        },
        201, true);
  });
  RegisterEditRoutes(srv, svc);
  RegisterReadRoutes(srv, svc, ws);
  return svc;
}

}  // namespace tandem::app

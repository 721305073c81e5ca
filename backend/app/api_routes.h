#pragma once
/** @file The /api/v1 routes of the workstation: domain calls in, wire JSON out. */

#include <memory>

#include "app/clearing_task.h"
#include "app/facet_service.h"
#include "app/live_camera_source.h"
#include "app/task_names.h"
#include "app/workstation.h"
#include "server/event_hub.h"
#include "server/http_server.h"

namespace tandem::app {

/** What the routes share and the caller must shut down before the executor goes. */
struct ApiServices {
  std::shared_ptr<FacetService> facets;
  /** Null without an executor. Call Shutdown() before destroying the executor. */
  std::shared_ptr<ClearingTask> clearing;
};

/**
 * Registers every /api/v1 route (state, snapshots and their images, facets, 3D view, head,
 * events, live stream) on `server`, and with an executor the robot job, e-stop and clearing
 * routes (job_routes.h, facet_routes.h). All references must outlive the server.
 */
ApiServices RegisterApiRoutes(server::HttpServer& server, Workstation& workstation,
                              server::EventHub& events, LiveCameraSource& live,
                              RobotExecutor* executor = nullptr);

/** The state document of GET /api/v1/state. */
nlohmann::json StateJson(const Workstation& workstation, const RobotExecutor* executor = nullptr);

}  // namespace tandem::app

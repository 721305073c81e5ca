#pragma once
/** @file The /api/v1 routes of the workstation: domain calls in, wire JSON out. */

#include "app/live_camera_source.h"
#include "app/robot_executor.h"
#include "app/workstation.h"
#include "server/event_hub.h"
#include "server/http_server.h"

namespace tandem::app {

/**
 * Registers every /api/v1 route (state, snapshots and their images, 3D view, head, events,
 * live stream) on `server`, and with an executor the robot job and e-stop routes
 * (job_routes.h). All references must outlive the server.
 */
void RegisterApiRoutes(server::HttpServer& server, Workstation& workstation,
                       server::EventHub& events, LiveCameraSource& live,
                       RobotExecutor* executor = nullptr);

/** The state document of GET /api/v1/state. */
nlohmann::json StateJson(const Workstation& workstation, const RobotExecutor* executor = nullptr);

}  // namespace tandem::app

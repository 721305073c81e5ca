#pragma once
/**
 * @file The robot job routes (issue 4, items 6 and 7): jobs (create from an object or a
 * selection's fit, preview, confirm, cancel), the e-stop, and the wiring that makes the
 * executor's physics the workstation's world and its jobs "job" events.
 */

#include <memory>
#include <nlohmann/json.hpp>

#include "app/facet_service.h"
#include "app/job_record.h"
#include "app/selection_service.h"
#include "app/task_names.h"
#include "app/workstation.h"
#include "server/event_hub.h"
#include "server/http_server.h"

namespace tandem::app {

/**
 * Registers /api/v1/jobs..., /api/v1/estop... (table in backend/app/README.md) over
 * `executor`; `selections` resolves {"selection_id"} jobs to their fit (may be null: then
 * only {"object"} jobs); `facets` resolves compliant jobs on a facet or a pixel ({"facet"} /
 * {"pixel"} with "action", paper 001; may be null). E-stop changes are published as "estop"
 * {engaged, reason}. All references must outlive the server.
 */
void RegisterJobRoutes(server::HttpServer& server, Workstation& workstation,
                       server::EventHub& events, RobotExecutor& executor,
                       std::shared_ptr<SelectionService> selections,
                       std::shared_ptr<FacetService> facets = nullptr);

/**
 * The executor's job callback for a workstation: publishes each change as a "job" event,
 * shows an awaiting job's plan in the 3D view (Workstation::SetPlanOverlay) until it runs
 * or is cancelled, and records each finished job in `recorder` (may be null).
 */
RobotExecutor::JobCallback MakeJobPublisher(server::EventHub& events, Workstation& workstation,
                                            std::shared_ptr<JobRecorder> recorder = nullptr);
/** The executor's world callback: the workstation renders what physics holds. */
RobotExecutor::WorldCallback MakeWorldSync(Workstation& workstation);

/**
 * The look before a pick (issue 12): the workstation's world model says how much of the
 * region is unknown; a look takes a snapshot (from the state the executor published) and
 * returns the planning world of the world model after it.
 */
task::LookHooks MakeLookHooks(Workstation& workstation);

/**
 * The head camera's frames for fetch jobs (paper 002; RobotExecutor::SetFrames): a snapshot of
 * the workstation from the state the executor published, stored like any other, so the page
 * shows what the fetch saw.
 */
task::FrameSource MakeFrames(Workstation& workstation);

/** A job as the routes and events show it. */
nlohmann::json JobJson(const JobInfo& job);

}  // namespace tandem::app

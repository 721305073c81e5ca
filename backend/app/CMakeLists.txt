# tandem_app: the wiring (workstation, routes, commands) as a library so tests can drive it;
# tandem: the executable.
add_library(tandem_app
  activity_routes.cc
  api_routes.cc
  cli_args.cc
  label_overlay.cc
  live_camera_source.cc
  robot_command.cc
  segment_command.cc
  segment_inputs.cc
  select_command.cc
  select_plan.cc
  selection_fitter.cc
  selection_migrations.cc
  selection_outline.cc
  selection_record.cc
  selection_routes.cc
  selection_service.cc
  selection_wire.cc
  service_http.cc
  selection_worker.cc
  serve_command.cc
  snapshot_command.cc
  workstation.cc
)
add_library(tandem::app ALIAS tandem_app)
target_link_libraries(tandem_app
  PUBLIC tandem::common tandem::scene tandem::render tandem::sensor tandem::perception
         tandem::store tandem::server tandem::task
  PRIVATE nlohmann_json::nlohmann_json)
tandem_target_warnings(tandem_app)

add_executable(tandem main.cc)
target_link_libraries(tandem PRIVATE tandem_app)
tandem_target_warnings(tandem)

# Issue 4: `tandem pick` and `tandem plan` (robot_commands.h), the job routes and records; the
# task module's outcomes as JSON.
target_sources(tandem_app PRIVATE pick_command.cc plan_command.cc wire_outcomes.cc)
target_sources(tandem_app PRIVATE job_routes.cc job_record.cc)
target_link_libraries(tandem_app PUBLIC tandem::planning tandem::sim tandem::grasp)

# The experiments' commands and JSON documents (`tandem experiment`, `tandem grasp-trials`);
# the protocols are the experiment module's.
target_sources(tandem_app PRIVATE experiment_command.cc grasp_trials_command.cc wire_experiment.cc)
# The perceived world (issue 12): GET /api/v1/world.
target_sources(tandem_app PRIVATE wire_world.cc)
target_link_libraries(tandem_app PUBLIC tandem::experiment)

# Facets of natural objects (issue 5, paper 001): facet sets, compliant jobs, the clearing task.
target_sources(tandem_app PRIVATE facet_service.cc facet_routes.cc clearing_task.cc clearing_command.cc)
target_sources(tandem_app PRIVATE facets_command.cc wire_facets.cc)
# Issue 14 (paper 002): `tandem table`, `tandem fetch-back`.
target_sources(tandem_app PRIVATE table_command.cc fetch_command.cc wire_fetch.cc
                                  doro_experiment_command.cc)
# Paper 002's table view and voice selection (issue 14, item 7): the routes of voice_routes.h
# and `tandem voice`.
target_sources(tandem_app PRIVATE voice_routes.cc voice_command.cc)
target_link_libraries(tandem_app PUBLIC tandem::voice)

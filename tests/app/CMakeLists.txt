tandem_add_test(workstation_test LABELS integration
  SOURCES workstation_test.cc
  LIBS tandem::app)
target_compile_definitions(workstation_test PRIVATE TANDEM_BIN="$<TARGET_FILE:tandem>")
add_dependencies(workstation_test tandem)

tandem_add_test(api_test LABELS integration
  SOURCES api_test.cc
  LIBS tandem::app PkgConfig::HTTPLIB)

tandem_add_test(service_http_test LABELS unit
  SOURCES service_http_test.cc
  LIBS tandem::app)

tandem_add_test(crash_test LABELS integration
  SOURCES crash_test.cc
  LIBS tandem::store PkgConfig::HTTPLIB)
target_compile_definitions(crash_test PRIVATE TANDEM_BIN="$<TARGET_FILE:tandem>")
add_dependencies(crash_test tandem)

tandem_add_test(selection_api_test LABELS integration
  SOURCES selection_api_test.cc
  LIBS tandem::app PkgConfig::HTTPLIB)

tandem_add_test(job_api_test LABELS integration slow
  SOURCES job_api_test.cc
  LIBS tandem::app PkgConfig::HTTPLIB)
tandem_add_test(robot_commands_test LABELS integration
  SOURCES robot_commands_test.cc
  LIBS tandem::app nlohmann_json::nlohmann_json)

tandem_add_test(select_test LABELS integration
  SOURCES select_test.cc
  LIBS tandem::app nlohmann_json::nlohmann_json)
target_compile_definitions(select_test PRIVATE TANDEM_BIN="$<TARGET_FILE:tandem>")
add_dependencies(select_test tandem)

tandem_add_test(facet_api_test LABELS integration slow
  SOURCES facet_api_test.cc
  LIBS tandem::app PkgConfig::HTTPLIB)

# Issue 5: compliant grasp, push and pull on the fixed-base arm (paper 001, section 5).
tandem_add_test(compliant_runner_test LABELS integration slow
  SOURCES compliant_runner_test.cc
  LIBS tandem::app nlohmann_json::nlohmann_json)

# Issue 5: `tandem facets` on a real organized cloud and on mOSD's unorganized test43.
tandem_add_test(facets_command_test LABELS integration
  SOURCES facets_command_test.cc
  LIBS tandem::app nlohmann_json::nlohmann_json)


# Issue 10, item 4: every route of the served workstation walked from its route table.
tandem_add_test(route_walk_test LABELS integration
  SOURCES route_walk_test.cc
  LIBS tandem::app PkgConfig::HTTPLIB)


# Issue 14: `tandem table` on a Doro snapshot and an mOSD cloud, its errors, and the Doro robot.
tandem_add_test(table_command_test LABELS integration
  SOURCES table_command_test.cc
  LIBS tandem::app)
target_compile_definitions(table_command_test PRIVATE TANDEM_BIN="$<TARGET_FILE:tandem>")
add_dependencies(table_command_test tandem)

# Issue 14, items 6 and 7: paper 002 on the wire (table view, voice selection from espeak-ng
# audio, the fetch job and the e-stop).
tandem_add_test(fetch_api_test LABELS integration slow
  SOURCES fetch_api_test.cc
  LIBS tandem::app PkgConfig::HTTPLIB)

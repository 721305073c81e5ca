# Browser tests: node's test runner drives Debian's Chromium through playwright-core
# (`npm install` here first; nothing is downloaded at test time). Each test exits 77, which
# ctest reports as skipped, when node packages, Chromium or the server binary are missing.
find_program(NODE_EXECUTABLE node)
if(NOT NODE_EXECUTABLE)
  message(STATUS "node not found: browser tests are not registered")
  return()
endif()

set(browser_dir ${CMAKE_CURRENT_SOURCE_DIR})

# tandem_add_browser_test(<name> <server target> <artifacts subfolder> <test file>...)
function(tandem_add_browser_test name server_target artifacts)
  add_test(NAME ${name}
    COMMAND ${NODE_EXECUTABLE} run.js ${ARGN}
    WORKING_DIRECTORY ${browser_dir})
  set_tests_properties(${name} PROPERTIES
    LABELS browser
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    RUN_SERIAL TRUE
    ENVIRONMENT "TANDEM_BIN=$<TARGET_FILE:${server_target}>;TANDEM_BROWSER_ARTIFACTS=${CMAKE_BINARY_DIR}/${artifacts}")
endfunction()

# Against the real executable once the app module provides it.
if(TARGET tandem)
  tandem_add_browser_test(browser_page tandem browser-artifacts page.test.js api.test.js)
  # Interactive selection (issue 3): rectangle, strokes, undo/redo, mask IoU, stroke latency.
  tandem_add_browser_test(browser_selection tandem browser-artifacts
    selection.test.js selection_state.test.js camera.test.js)
  # Robot side of the page (issue 4): pick with preview and confirm, progress, place at a
  # clicked table point, e-stop by key. Runs physics as fast as it goes (--sim-speed 0);
  # a pick is ~30 s of physics, the first fit builds the model database.
  tandem_add_browser_test(browser_robot tandem browser-artifacts robot.test.js robot_state.test.js)
  set_tests_properties(browser_robot PROPERTIES TIMEOUT 900)
  # Facets (issue 5): the facet view, the context menu from the server's facet doc, a grasp and
  # an "act here" push as compliant jobs, the long press. Physics as fast as it goes.
  tandem_add_browser_test(browser_facets tandem browser-artifacts facets.test.js)
  set_tests_properties(browser_facets PROPERTIES TIMEOUT 900)
  # The operator's page (issue 9): the e-stop from every overlay while the arm moves (real
  # time), the layout at three sizes, Home arm, the enlarged 3D view on a plan, the page
  # without a token, the activity log after a reload, a facet grasp that fails its lift.
  tandem_add_browser_test(browser_operator tandem browser-artifacts operator.test.js)
  set_tests_properties(browser_operator PROPERTIES TIMEOUT 900)
  # Fetch from the back row (issue 14; paper 002): the table view, row then object, voice by
  # espeak-ng through Chromium's fake microphone, the fetch job's stages, the E-STOP.
  tandem_add_browser_test(browser_fetch tandem browser-artifacts fetch.test.js fetch_state.test.js)
endif()
# Against tests/server/fake_workstation: the page and the server library end to end.
if(TARGET fake_workstation)
  tandem_add_browser_test(browser_page_fake fake_workstation browser-artifacts/fake
    page.test.js api.test.js)
endif()

add_test(NAME web_typecheck COMMAND ${NODE_EXECUTABLE} typecheck.js WORKING_DIRECTORY ${browser_dir})
set_tests_properties(web_typecheck PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 120)

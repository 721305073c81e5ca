# The planning tests wire sim's Bullet collision checker in as the validity function, as the
# app does; the planning library itself does not link sim.
tandem_add_test(planning_test LABELS unit
  SOURCES ik_test.cc joint_space_planner_test.cc thin_board_test.cc trajectory_test.cc
  LIBS tandem::planning tandem::sim)
target_include_directories(planning_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Issue 4: pick-and-place stage planning (Bullet checker as the validity function).
tandem_add_test(pick_place_test LABELS unit
  SOURCES pick_place_test.cc
  LIBS tandem::planning tandem::sim)
target_include_directories(pick_place_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Issue 4 item 5: base placement, base paths and head aiming (Bullet checker as validity).
tandem_add_test(base_placement_test LABELS unit
  SOURCES base_placement_test.cc
  LIBS tandem::planning tandem::sim)
target_include_directories(base_placement_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Issue 14, item 1: the Doro's 6-DOF Jaco solves what it can reach and reports what it cannot.
tandem_add_test(jaco_ik_test LABELS unit
  SOURCES jaco_ik_test.cc
  LIBS tandem::planning tandem::scene)

# sim_world_test drives grasps with planning's IK (a test-only dependency).
tandem_add_test(sim_test LABELS unit
  SOURCES collision_checker_test.cc sim_world_test.cc
  LIBS tandem::sim tandem::planning)
target_include_directories(sim_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_sources(sim_test PRIVATE pile_test.cc)
# Issue 5: the gripper's spring contacts with static bodies, the bin, object resets.
tandem_add_test(support_contact_test LABELS unit
  SOURCES support_contact_test.cc
  LIBS tandem::sim tandem::planning)
# Issue 12, item 6: invisible and non-physical objects (the simulator's honesty checks).
tandem_add_test(honesty_flags_test LABELS integration
  SOURCES honesty_flags_test.cc
  LIBS tandem::sim tandem::sensor tandem::render tandem::scene)

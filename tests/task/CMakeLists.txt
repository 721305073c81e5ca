# tests/task: the task module (issue 11, item 1): picks, drives, compliant actions, recovery
# motions and the robot executor, in physics.
# Issue 4: pick and place in physics, and the pick/plan commands called as main calls them.
# (Links app for the outcomes' JSON, which app owns.)
tandem_add_test(pick_runner_test LABELS integration slow
  SOURCES pick_runner_test.cc
  LIBS tandem::task tandem::app tandem::experiment)
tandem_add_test(robot_executor_test LABELS integration slow
  SOURCES robot_executor_test.cc
  LIBS tandem::task tandem::experiment)
# Issue 9: recovery motions (home, gripper, jog), job state after failures, compliant previews.
tandem_add_test(recovery_test LABELS integration slow
  SOURCES recovery_test.cc
  LIBS tandem::task)

# Issue 10, item 2: every default-scene object picked under three seeds and judged as a whole
# (placed, released, nothing disturbed), run as one process in shuffled order.
add_executable(pick_outcome_test pick_outcome_test.cc)
target_link_libraries(pick_outcome_test PRIVATE tandem::task tandem::experiment GTest::gtest
                      GTest::gtest_main)
tandem_target_warnings(pick_outcome_test)
add_test(NAME pick_outcome_shuffled
  COMMAND pick_outcome_test --gtest_shuffle --gtest_random_seed=7)
set_tests_properties(pick_outcome_shuffled PROPERTIES LABELS "integration;slow" TIMEOUT 1500)

# The outcomes' typed statuses and their API words.
tandem_add_test(statuses_test LABELS unit
  SOURCES statuses_test.cc
  LIBS tandem::task)

# Issue 12, items 3 and 6: picks planned on the perceived world model only; a post that only
# the camera has is avoided, one that only physics has is hit and reported by the judge.
tandem_add_test(perceived_pick_test LABELS integration slow
  SOURCES perceived_pick_test.cc
  LIBS tandem::task tandem::sensor tandem::render)

# tandem_task: execution on the robot (issue 11, item 1): pick and place, drives and head
# motions, paper 001's compliant grasp / push / pull, paper 002's fetch from the back row,
# recovery motions, and the robot executor (jobs, preview and confirmation, cancel, e-stop).
# It moves the robot through sim (the simulated robot's hardware) and plans with planning; it
# knows no HTTP, SQLite or JSON.
add_library(tandem_task
  pick_runner.cc
  pick_execution.cc
  pick_stages.cc
  base_motion.cc
  compliant_runner.cc
  compliant_motion.cc
  compliant_grasp.cc
  compliant_push.cc
  motion_runner.cc
  robot_executor.cc
  robot_jobs.cc
  statuses.cc
  planning_world.cc
  fetch_back.cc
  fetch_geometry.cc
)
add_library(tandem::task ALIAS tandem_task)
target_link_libraries(tandem_task
  PUBLIC tandem::common tandem::scene tandem::planning tandem::sim tandem::grasp
         tandem::perception)
tandem_target_warnings(tandem_task)

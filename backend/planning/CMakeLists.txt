# OMPL 1.5 (Debian libompl-dev) ships a CMake config with variables, not targets; wrap them in a
# private interface target so that only this module's .cc files see OMPL's and Boost's headers.
find_package(ompl 1.5 REQUIRED)
add_library(tandem_planning_ompl INTERFACE)
target_include_directories(tandem_planning_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(tandem_planning_ompl INTERFACE ${OMPL_LIBRARIES})

add_library(tandem_planning
  kinematic_chain.cc
  ik.cc
  joint_space.cc
  joint_space_planner.cc
  trajectory.cc
  path_check.cc
  pick_place.cc
  base_placement.cc
)
add_library(tandem::planning ALIAS tandem_planning)
# planning knows nothing of physics: the validity check is injected as a std::function.
target_link_libraries(tandem_planning
  PUBLIC tandem::scene
  PRIVATE tandem_planning_ompl)
tandem_target_warnings(tandem_planning)

add_library(tandem_grasp
  grasp_types.cc
  surface_sampler.cc
  internal_gripper_check.cc
  grasp_generator.cc
  grasp_cache.cc
  object_database.cc
)
add_library(tandem::grasp ALIAS tandem_grasp)
# grasp consumes perception's fits (the object database hands FitObject its point models);
# perception never depends on grasp.
target_link_libraries(tandem_grasp
  PUBLIC tandem::scene tandem::perception
  PRIVATE nlohmann_json::nlohmann_json)
tandem_target_warnings(tandem_grasp)

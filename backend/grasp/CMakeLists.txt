add_library(tandem_grasp
  grasp_types.cc
  surface_sampler.cc
  internal_gripper_check.cc
  grasp_generator.cc
  grasp_cache.cc
)
add_library(tandem::grasp ALIAS tandem_grasp)
target_link_libraries(tandem_grasp
  PUBLIC tandem::scene
  PRIVATE nlohmann_json::nlohmann_json)
tandem_target_warnings(tandem_grasp)

# Bullet 3.24 (Debian libbullet-dev, single precision): its pkg-config file gives an imported
# target whose include paths are SYSTEM; only .cc files and internal_* headers include it.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)

add_library(tandem_sim
  internal_bullet_shapes.cc
  sim_world_build.cc
  collision_checker.cc
  sim_world.cc
)
add_library(tandem::sim ALIAS tandem_sim)
target_link_libraries(tandem_sim
  PUBLIC tandem::scene
  PRIVATE PkgConfig::BULLET)
tandem_target_warnings(tandem_sim)
target_sources(tandem_sim PRIVATE pile.cc)
# The one door to the simulator's truth (issue 12): sim/ground_truth.h.
target_sources(tandem_sim PRIVATE ground_truth.cc outcome_judge.cc sensor_scene.cc
                                  internal_occupancy_field.cc)

add_library(tandem_scene
  mesh.cc
)
add_library(tandem::scene ALIAS tandem_scene)
target_link_libraries(tandem_scene PUBLIC tandem::common)
tandem_target_warnings(tandem_scene)

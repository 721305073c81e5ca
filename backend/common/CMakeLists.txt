add_library(tandem_common
  camera.cc
  check.cc
  image_io.cc
  log.cc
  snapshot.cc
)
add_library(tandem::common ALIAS tandem_common)
target_include_directories(tandem_common PUBLIC ${PROJECT_SOURCE_DIR}/backend)
target_link_libraries(tandem_common
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE PNG::PNG PkgConfig::TURBOJPEG)
tandem_target_warnings(tandem_common)

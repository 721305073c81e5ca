# OpenCV's imgcodecs reads the image formats libpng and turbojpeg do not (BMP, TIFF, PPM, ...);
# its headers reach only image_decode_opencv.cc, so common stays quick to compile.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_library(tandem_common
  camera.cc
  check.cc
  image_io.cc
  image_decode_opencv.cc
  log.cc
  snapshot.cc
)
add_library(tandem::common ALIAS tandem_common)
target_include_directories(tandem_common PUBLIC ${PROJECT_SOURCE_DIR}/backend)
target_link_libraries(tandem_common
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE PNG::PNG PkgConfig::TURBOJPEG opencv_core opencv_imgcodecs)
set_source_files_properties(image_decode_opencv.cc PROPERTIES INCLUDE_DIRECTORIES
  "${OpenCV_INCLUDE_DIRS}")
tandem_target_warnings(tandem_common)

# OpenCV stays private to this module (cmake/Dependencies.cmake does not know it yet): only
# the benchmark's baseline (cv::grabCut) and the max-flow comparison use it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(tandem_perception
  color_model.cc
  range_model.cc
  graph_cut_segmenter.cc
  internal_grid_max_flow.cc
  internal_graph_level.cc
  internal_energy.cc
  internal_model_fit.cc
  internal_validate.cc
)
add_library(tandem::perception ALIAS tandem_perception)
target_link_libraries(tandem_perception
  PUBLIC tandem::common
  PRIVATE ${OpenCV_LIBS})
target_include_directories(tandem_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
tandem_target_warnings(tandem_perception)

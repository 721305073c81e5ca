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
  internal_depth_cues.cc
  internal_seeds.cc
  internal_model_fit.cc
  internal_validate.cc
  internal_fit_points.cc
  object_fitter.cc
  silhouette_fit.cc
  points_target.cc
  point_model.cc
  simulated_operator.cc
)
add_library(tandem::perception ALIAS tandem_perception)
# Perception depends on common (and may on scene) only: never render, sensor, grasp or server
# (ARCHITECTURE.md; tests/common/dependency_rules_test checks the includes).
target_link_libraries(tandem_perception
  PUBLIC tandem::common
  PRIVATE ${OpenCV_LIBS})
target_include_directories(tandem_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
tandem_target_warnings(tandem_perception)
# Model fitting (issue 3, item 2) against the caller's point models (the object database and
# its grasps live in grasp, which consumes the fits); PCL (ICP, RANSAC, clustering) is
# included by object_fitter.cc, internal_fit_points.cc and internal_facet_pcl.cc only.
target_link_libraries(tandem_perception PRIVATE tandem_pcl)
# GCC 12 reports a false -Warray-bounds inside Eigen's umeyama (instantiated by PCL's ICP,
# Eigen 3.4's SSE load of a 3-float vector); only this file instantiates it.
set_source_files_properties(object_fitter.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
# Facets (issue 5, paper 001 section 4): own PCA-window normals and regions
# (internal_facet_steps.cc, OpenCV's mean shift), PCL's integral-image normals and RANSAC
# plane in internal_facet_pcl.cc only.
target_sources(tandem_perception PRIVATE facets.cc internal_facet_steps.cc internal_facet_pcl.cc)
# Table height, objects and rows (issue 14, paper 002): PCL's organized multi-plane
# segmentation and connected components in internal_table_pcl.cc only.
target_sources(tandem_perception PRIVATE table_scene.cc internal_table_pcl.cc)
# The perceived world model (issue 12): supports, fitted objects, and the rest as occupancy
# in an OctoMap (Debian liboctomap-dev), included by world_model.cc only.
# Its distance field for collision checks is DynamicEDT3D (Debian libdynamicedt3d-dev).
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
target_sources(tandem_perception PRIVATE world_model.cc)
target_include_directories(tandem_perception SYSTEM PRIVATE
  ${OCTOMAP_INCLUDE_DIRS} ${DYNAMICEDT3D_INCLUDE_DIRS})
target_link_libraries(tandem_perception PRIVATE ${OCTOMAP_LIBRARIES} ${DYNAMICEDT3D_LIBRARIES})

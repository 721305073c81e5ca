# Benchmarks: plain executables that print timings (no timed assertions).
add_executable(render_bench render_bench.cc)
# Raw GL only for the readback-variant measurements (RGB vs RGBA vs PBO).
target_link_libraries(render_bench PRIVATE tandem::render OpenGL::OpenGL)
target_compile_definitions(render_bench PRIVATE GL_GLEXT_PROTOTYPES)
tandem_target_warnings(render_bench)

# TCP_NODELAY on vs off, measured in the same run.
add_executable(http_bench http_bench.cc)
target_link_libraries(http_bench PRIVATE tandem::server PkgConfig::HTTPLIB)
tandem_target_warnings(http_bench)

# Snapshot cost, 3D view and live stream rates of the default scene.
add_executable(workstation_bench workstation_bench.cc)
target_link_libraries(workstation_bench PRIVATE tandem::app)
tandem_target_warnings(workstation_bench)

# Interactive segmentation (issues 3, 10) against cv::grabCut on the GrabCut benchmark: tuned on
# one half of the images, reported on the other; speed at 640x480 and on a 2448x2050 snapshot.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(segmentation_bench segmentation_bench.cc)
target_link_libraries(segmentation_bench PRIVATE
  tandem::perception ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(segmentation_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(segmentation_bench PRIVATE
  TANDEM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
tandem_target_warnings(segmentation_bench)

# Color vs range vs color+range selection (issue 3): rendered look-alike scenes and mOSD clouds.
add_executable(selection_cues_bench selection_cues_bench.cc)
target_link_libraries(selection_cues_bench PRIVATE
  tandem::perception tandem::sensor tandem_sensor_pcl tandem::scene tandem::render
  nlohmann_json::nlohmann_json)
target_compile_definitions(selection_cues_bench PRIVATE
  TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANDEM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
tandem_target_warnings(selection_cues_bench)

# Planning (issue 4): 100 random reachable grasp queries, several planners, Bullet collision
# checks against a sphere-checker baseline in the same run, physics real-time factor.
add_executable(planning_bench planning_bench.cc)
target_link_libraries(planning_bench PRIVATE tandem::planning tandem::sim)
tandem_target_warnings(planning_bench)

# Physics (issue 4): SimWorld real-time factor, resting scene and a scripted pick, old
# parameters against the current defaults in the same run.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE tandem::planning tandem::sim)
tandem_target_warnings(sim_bench)

# Facets (issue 5): mOSD coverage and purity, time per step at 640x480 against PCL's
# integral-image normals alone in the same run.
add_executable(facet_bench facet_bench.cc)
target_link_libraries(facet_bench PRIVATE tandem::perception tandem::sensor tandem_pcl)
target_compile_definitions(facet_bench PRIVATE
  TANDEM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
tandem_target_warnings(facet_bench)

# The perceived world model (issue 12): one update per 640x480 snapshot, step by step.
find_package(octomap REQUIRED)
add_executable(world_model_bench world_model_bench.cc)
target_link_libraries(world_model_bench PRIVATE
  tandem::perception tandem::sensor tandem::scene tandem::render tandem::sim tandem::task
  ${OCTOMAP_LIBRARIES})
target_include_directories(world_model_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
tandem_target_warnings(world_model_bench)

# Issue 14 (paper 002): table, objects and rows on a 640x480 Doro frame beside PCL's organized
# multi-plane segmentation alone in the same run; object counts on the mOSD clouds.
add_executable(table_scene_bench table_scene_bench.cc)
target_link_libraries(table_scene_bench PRIVATE
  tandem::perception tandem::sensor tandem_sensor_pcl tandem::scene tandem::render)
target_compile_definitions(table_scene_bench PRIVATE
  TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANDEM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
tandem_target_warnings(table_scene_bench)

# PCL's include paths and definitions (which drag in VTK and Qt) reach only internal_pcl.cc:
# it is built as its own small library, so the rest of sensor compiles without them.
add_library(tandem_sensor_pcl STATIC internal_pcl.cc)
target_link_libraries(tandem_sensor_pcl PUBLIC tandem::common PRIVATE tandem_pcl)
set_target_properties(tandem_sensor_pcl PROPERTIES POSITION_INDEPENDENT_CODE ON)
tandem_target_warnings(tandem_sensor_pcl)

add_library(tandem_sensor
  depth_model.cc
  false_color.cc
  head_camera.cc
  internal_json.cc
  recorded_source.cc
  simulated_camera.cc
  snapshot_io.cc
)
add_library(tandem::sensor ALIAS tandem_sensor)
# sensor depends on render for the simulated camera (ARCHITECTURE.md); PCL stays private.
target_link_libraries(tandem_sensor
  PUBLIC tandem::common tandem::render
  PRIVATE tandem_sensor_pcl nlohmann_json::nlohmann_json)
tandem_target_warnings(tandem_sensor)

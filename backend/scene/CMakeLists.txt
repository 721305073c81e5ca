add_library(tandem_scene
  mesh.cc
  mesh_loader.cc
  robot_model.cc
  kinematics.cc
  body_boxes.cc
  world.cc
  world_json.cc
  resources.cc
  scene_robot.cc
  object_generator.cc
  natural_objects.cc
  internal_urdf_check.cc
  internal_console_capture.cc
  internal_json_field.cc
)
add_library(tandem::scene ALIAS tandem_scene)
target_link_libraries(tandem_scene
  PUBLIC tandem::common
  # urdfdom's targets bring TinyXML (the internal_urdf_check uses it too) and console_bridge.
  PRIVATE assimp::assimp urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
tandem_target_warnings(tandem_scene)

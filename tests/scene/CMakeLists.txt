tandem_add_test(scene_test LABELS unit
  SOURCES mesh_test.cc mesh_loader_test.cc robot_model_test.cc kinematics_test.cc
          world_test.cc object_generator_test.cc natural_objects_test.cc
  LIBS tandem::scene)

tandem_add_test(grasp_test LABELS unit
  SOURCES surface_sampler_test.cc grasp_generator_test.cc grasp_cache_test.cc
          object_database_test.cc
  LIBS tandem::grasp)

tandem_add_test(common_test LABELS unit
  SOURCES camera_test.cc image_io_test.cc check_test.cc
  LIBS tandem::common)

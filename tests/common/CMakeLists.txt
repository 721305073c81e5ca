tandem_add_test(common_test LABELS unit
  SOURCES camera_test.cc image_io_test.cc check_test.cc snapshot_test.cc
  LIBS tandem::common)
# Issue 11, item 9: ARCHITECTURE.md's module rules checked on backend/'s includes and links
# (reads the sources at run time, so it needs no library).
tandem_add_test(dependency_rules_test LABELS unit
  SOURCES dependency_rules_test.cc)
# Issue 11: no backend .cc file over 600 lines, no function body over 90 (reads the sources at
# run time, so it needs no library).
tandem_add_test(code_size_test LABELS unit
  SOURCES code_size_test.cc)
# Issue 12: the one door to the simulator's truth (sim/ground_truth.h) and who may open it.
tandem_add_test(truth_door_test LABELS unit
  SOURCES truth_door_test.cc)

tandem_add_test(perception_test LABELS unit
  SOURCES grid_max_flow_test.cc color_model_test.cc range_model_test.cc energy_test.cc
          graph_cut_segmenter_test.cc
  LIBS tandem::perception)
tandem_add_test(object_fitter_test LABELS unit
  SOURCES object_fitter_test.cc
  LIBS tandem::perception)

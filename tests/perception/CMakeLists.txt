tandem_add_test(perception_test LABELS unit
  SOURCES grid_max_flow_test.cc color_model_test.cc range_model_test.cc energy_test.cc
          graph_cut_segmenter_test.cc
  LIBS tandem::perception)
tandem_add_test(object_fitter_test LABELS unit
  SOURCES object_fitter_test.cc
  LIBS tandem::perception)
# Issue 5: facets (paper 001, section 4) on ray-cast boxes and the mOSD tabletop clouds.
tandem_add_test(facets_test LABELS unit
  SOURCES facets_test.cc
  LIBS tandem::perception nlohmann_json::nlohmann_json)

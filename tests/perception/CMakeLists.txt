tandem_add_test(perception_test LABELS unit
  SOURCES grid_max_flow_test.cc color_model_test.cc range_model_test.cc energy_test.cc
          graph_cut_segmenter_test.cc depth_cues_test.cc seeds_test.cc
  LIBS tandem::perception)
# The candidate models come from grasp's object database (the test links upward; perception
# itself does not).
tandem_add_test(object_fitter_test LABELS unit
  SOURCES object_fitter_test.cc
  LIBS tandem::perception tandem::grasp)
# Issue 5: facets (paper 001, section 4) on ray-cast boxes and the mOSD tabletop clouds.
# (Links app for the facet set's JSON, which app owns: app/wire_facets.h.)
tandem_add_test(facets_test LABELS unit
  SOURCES facets_test.cc
  LIBS tandem::perception tandem::sensor tandem::app nlohmann_json::nlohmann_json)
# Issue 10: the README's facet figures on the mOSD clouds (strict coverage and purity), scored
# as facet_bench scores them.
tandem_add_test(facet_figures_test LABELS integration
  SOURCES facet_figures_test.cc
  LIBS tandem::perception tandem::sensor)
# Issue 10: the README's GrabCut figures (default parameters, 34 images, segmentation_bench's
# protocol); OpenCV reads the images as the bench does (7 are BMP).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
tandem_add_test(grabcut_figures_test LABELS integration
  SOURCES grabcut_figures_test.cc
  LIBS tandem::perception ${OpenCV_LIBS})
target_include_directories(grabcut_figures_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Issue 12: the perceived world model on the default scene as the head camera sees it.
tandem_add_test(world_model_test LABELS integration
  SOURCES world_model_test.cc
  LIBS tandem::perception tandem::sensor tandem::scene)
# Issue 12, item 4: glass fitted from its outline standing on the support.
tandem_add_test(silhouette_fit_test LABELS integration
  SOURCES silhouette_fit_test.cc
  LIBS tandem::perception tandem::sensor tandem::scene tandem::grasp)
# Issue 13: the README's mOSD figures (rectangle-only IoU per cue on the organized clouds,
# selection_cues_bench's protocol).
tandem_add_test(mosd_figures_test LABELS integration
  SOURCES mosd_figures_test.cc
  LIBS tandem::perception tandem::sensor)
# Issue 14: table height, objects and rows (paper 002) on the Doro scene as its head camera
# sees it (Kinect noise), at table heights 0.70-1.00 m.
tandem_add_test(table_scene_test LABELS integration
  SOURCES table_scene_test.cc
  LIBS tandem::perception tandem::sensor tandem::scene)

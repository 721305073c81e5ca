# Real EGL rendering (Mesa's surfaceless platform on a CPU): labelled integration.
tandem_add_test(renderer_test LABELS integration SOURCES renderer_test.cc LIBS tandem::render)
target_compile_definitions(renderer_test PRIVATE
  TANDEM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
tandem_add_test(render_thread_test LABELS integration SOURCES render_thread_test.cc
  LIBS tandem::render)
tandem_add_test(draw_list_test LABELS unit SOURCES draw_list_test.cc LIBS tandem::render)

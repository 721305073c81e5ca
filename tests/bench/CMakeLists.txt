# Benchmarks: plain executables that print timings (no timed assertions).
add_executable(render_bench render_bench.cc)
# Raw GL only for the readback-variant measurements (RGB vs RGBA vs PBO).
target_link_libraries(render_bench PRIVATE tandem::render OpenGL::OpenGL)
target_compile_definitions(render_bench PRIVATE GL_GLEXT_PROTOTYPES)
tandem_target_warnings(render_bench)

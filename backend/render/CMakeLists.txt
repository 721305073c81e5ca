add_library(tandem_render
  draw_list.cc
  internal_egl_context.cc
  internal_gl_check.cc
  internal_gl_framebuffer.cc
  internal_gl_mesh_cache.cc
  internal_gl_program.cc
  render_thread.cc
  renderer.cc
)
add_library(tandem::render ALIAS tandem_render)
target_link_libraries(tandem_render
  PUBLIC tandem::scene Threads::Threads
  PRIVATE OpenGL::OpenGL OpenGL::EGL)
# libOpenGL (glvnd) exports the core entry points, so prototypes are enough: no GL loader.
target_compile_definitions(tandem_render PRIVATE GL_GLEXT_PROTOTYPES)
tandem_target_warnings(tandem_render)

set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(shader_files
  ${shader_dir}/phong.vert
  ${shader_dir}/phong.frag
  ${shader_dir}/geometry.frag
)
tandem_embed_files(tandem_render tandem::render::shaders ${shader_files})

# tandem_embed_files(<target> <namespace> <file>...) compiles the given text files (GLSL
# shaders, web assets) into the target as string constants, looked up by file name through
# a generated `<namespace>::EmbeddedFile(std::string_view name)` function.
function(tandem_embed_files target ns)
  set(out_cc ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cc)
  set(inputs ${ARGN})
  add_custom_command(
    OUTPUT ${out_cc}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out_cc} -DNS=${ns} "-DINPUTS=${inputs}"
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_files_script.cmake
    DEPENDS ${inputs} ${PROJECT_SOURCE_DIR}/cmake/embed_files_script.cmake
    COMMENT "Embedding ${ns} files into ${target}"
    VERBATIM)
  target_sources(${target} PRIVATE ${out_cc})
endfunction()

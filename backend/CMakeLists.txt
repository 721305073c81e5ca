# One library per module, in dependency order (ARCHITECTURE.md: no cycles).
# Modules not yet written are skipped while the tree is being built up.
foreach(module common scene render sensor perception grasp planning sim task experiment store server voice app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

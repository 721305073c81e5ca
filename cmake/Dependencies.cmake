# Every third-party dependency is found here, once, from Debian's packages.
# Why each was chosen: third_party_notes/<name>.md.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PNG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
# Only the PCL components we use: naming them keeps VTK's visualisation stack out.
# kdtree ... registration: model fitting (perception/object_fitter.cc).
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters sample_consensus
             features segmentation registration)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# cpp-httplib: Debian ships it split into a header plus a compiled shared library.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# PCL's exported variables are not a target; wrap them in one so that only the files
# that link it see its (heavy) include paths.
add_library(tandem_pcl INTERFACE)
target_include_directories(tandem_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(tandem_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(tandem_pcl INTERFACE ${PCL_DEFINITIONS})

# Voice selection (paper 002, section 5.2): CMU pocketsphinx decodes the operator's phrase
# against a JSGF grammar; libsndfile reads the uploaded audio, libsamplerate resamples it to
# the acoustic model's 16 kHz. Why these: third_party_notes/pocketsphinx.md.
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which the package does not have
# (its headers are under the multiarch include dir): keep the include dirs that exist.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
add_library(tandem_pocketsphinx INTERFACE)
foreach(dir ${POCKETSPHINX_INCLUDE_DIRS})
  if(EXISTS ${dir})
    target_include_directories(tandem_pocketsphinx SYSTEM INTERFACE ${dir})
  endif()
endforeach()
target_link_libraries(tandem_pocketsphinx INTERFACE ${POCKETSPHINX_LINK_LIBRARIES})
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile samplerate)
pkg_get_variable(POCKETSPHINX_MODELDIR pocketsphinx modeldir)

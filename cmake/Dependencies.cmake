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

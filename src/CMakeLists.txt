# The core library target, qaview::qaview, and the components beside it: qaview::serve (the
# web server, src/serve; cpp-httplib) and qaview::imdf (IMDF import, src/world/imdf*.cpp; PROJ),
# each its own library that links the core (QAVIEW_WITH_SERVE / QAVIEW_WITH_IMDF). Each module
# folder adds its sources with target_sources() so that the folder tree stays a picture of the API:
#   core/        errors, progress, atomic file output, validation, small helpers
#   render/      PNG images and map pictures for people to look at
#   world/       W = (M2D, MS, D) and M3D: maps, annotations, knowledge base, voxels
#   topology/    places and viewpoints by Gibbs sampling
#   visibility/  ray casting and viewpoint scoring
#   language/    questions to descriptors z = (l, t)
#   base/        the shared vocabulary: the scene, the query and its one parse, combinations
#   pipeline/    question → descriptors → fields → scores: one call (the facade)
#   execution/   the robot interfaces and the closed loop over them
#   sim/         a simulated robot with depth and colour cameras in a true world
#   session/     a robot, its scene and the closed loop wired together (qaview-ask)
#   memory/      the crash-safe image memory, recording, patrols and recall (qaview-recall)
#   serve/       the question queue, the JSON API and the web server (qaview-serve; the serve component)
#   experiment/  Experiment I: the judge from the ground truth and the methods compared
add_library(qaview)
add_library(qaview::qaview ALIAS qaview)
set_target_properties(qaview PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME qaview POSITION_INDEPENDENT_CODE ON
  # No -Dqaview_EXPORTS (nothing uses it): the shared and static builds then compile the same
  # commands, which ccache shares (cmake/scripts/build.sh).
  DEFINE_SYMBOL "")
target_compile_features(qaview PUBLIC cxx_std_20)
target_include_directories(qaview PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qaview
  PUBLIC Eigen3::Eigen qaview_octomap Threads::Threads
  PRIVATE embree CGAL::CGAL yaml-cpp nlohmann_json::nlohmann_json SQLite::SQLite3 PNG::PNG TBB::tbb ICU::uc PkgConfig::GMPP)
qaview_set_warnings(qaview)

# qaview_add_component(<name>): the library qaview_<name> (libqaview_<name>), exported as
# qaview::<name>, over the core; its sources may use the core's private headers (src/).
function(qaview_add_component name)
  add_library(qaview_${name})
  add_library(qaview::${name} ALIAS qaview_${name})
  set_target_properties(qaview_${name} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON DEFINE_SYMBOL ""
    # Installed beside libqaview: a consumer's run path names only the libraries it links itself.
    INSTALL_RPATH "$<IF:$<PLATFORM_ID:Darwin>,@loader_path,$ORIGIN>")
  target_link_libraries(qaview_${name} PUBLIC qaview)
  target_include_directories(qaview_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  qaview_set_warnings(qaview_${name})
endfunction()
if(QAVIEW_WITH_SERVE)
  qaview_add_component(serve)  # sources and links: serve/CMakeLists.txt
else()
  message(STATUS "qaview: QAVIEW_WITH_SERVE=OFF: no qaview::serve, no qaview-serve, its tests and benchmark skipped")
endif()
if(QAVIEW_WITH_IMDF)
  qaview_add_component(imdf)  # sources and links: world/CMakeLists.txt
else()
  message(STATUS "qaview: QAVIEW_WITH_IMDF=OFF: no qaview::imdf, no qaview-import-imdf, its test skipped")
endif()

foreach(module core render world topology visibility language base pipeline execution sim session memory serve experiment)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
endforeach()

# The parsers the fuzz targets (tests/fuzz) drive, instrumented for libFuzzer's coverage in a
# fuzzing build; the rest of the library is not (the tests of that build run at the sanitizers' speed).
if(QAVIEW_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  get_target_property(qaview_sources qaview SOURCES)
  list(FILTER qaview_sources INCLUDE REGEX "/language/|/world/(occupancy_map|semantic_map|voxel_map|detail/image_io|detail/map_pixels|detail/polygon_validation)\\.cpp$")
  set_source_files_properties(${qaview_sources} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

# The example-building generator and other example programs.
# examples/embed is NOT built here: it is a separate project built against an installed qaview
# (see tests/examples).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/building/CMakeLists.txt)
  add_subdirectory(building)
endif()

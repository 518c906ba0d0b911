# Benchmarks: separate executables that print figures and JSON; never run by ctest.
# Run each from a Release build; benchmarks/<module>/README.md says how and holds the figures.
function(qaview_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE qaview::qaview)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE QAVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  qaview_set_warnings(${name})
endfunction()

foreach(module topology visibility language sim execution memory serve answering)
  add_subdirectory(${module})
endforeach()

include(Catch)

# Catch2's implementation, compiled once for every test executable, and the mains (small).
add_library(qaview_catch_impl OBJECT support/catch_impl.cpp)
target_link_libraries(qaview_catch_impl PUBLIC Catch2::Catch2)
add_library(qaview_catch_main OBJECT support/catch_main.cpp)
# Main of real-data tests: skips (exit 77) when ../shared/data is absent.
add_library(qaview_catch_main_real_data OBJECT support/catch_main_real_data.cpp)
target_link_libraries(qaview_catch_main_real_data PUBLIC Catch2::Catch2)
target_compile_definitions(qaview_catch_main_real_data PRIVATE QAVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Test sources compile at -O1 in Release builds: the work they test runs in the library (at
# the build type's flags), and Catch2's expansions compile ~30 % faster (test_executor.cpp:
# 18.7 s at -O3, 12.8 s at -O1).
function(qaview_test_optimisation target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release,MinSizeRel>:-O1>)
endfunction()
qaview_test_optimisation(qaview_catch_impl)

# ctest splits a discovered test name at ';' into names that match nothing: refuse them.
function(qaview_check_test_names)
  foreach(src ${ARGN})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${src} bad REGEX "(TEST_CASE|SECTION)\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${src}: a test or section name contains ';' (ctest would split it): ${bad}")
    endif()
  endforeach()
endfunction()

# One ctest test per TEST_CASE (each case in its own process), or with QAVIEW_TEST_PER_CASE=OFF
# one per test executable: its cases in one process, sharing the fixtures it loads once (the
# example scene). The sanitizer build uses OFF, since there loading the scene again for every
# case took most of the suite's time.
option(QAVIEW_TEST_PER_CASE "One ctest test per Catch2 test case (OFF: one per test executable)" ON)
# qaview_register_tests(<name> <timeout per case> [ctest properties...]).
function(qaview_register_tests name timeout)
  if(QAVIEW_TEST_PER_CASE)
    catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests PROPERTIES ${ARGN} TIMEOUT ${timeout})
  else()
    add_test(NAME ${name} COMMAND ${name} --warn NoTests)
    math(EXPR whole "${timeout} * 4")
    set_tests_properties(${name} PROPERTIES ${ARGN} TIMEOUT ${whole})
  endif()
endfunction()

# qaview_add_test(<name> <sources>...): a Catch2 test executable, one ctest test per TEST_CASE.
function(qaview_add_test name)
  qaview_check_test_names(${ARGN})
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:qaview_catch_main>
                 $<TARGET_OBJECTS:qaview_catch_impl>)
  target_link_libraries(${name} PRIVATE qaview::qaview Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE QAVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QAVIEW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  qaview_set_warnings(${name})
  qaview_test_optimisation(${name})
  # --warn NoTests: a test whose name filter matches no case fails instead of passing silently.
  qaview_register_tests(${name} 600)
endfunction()

# qaview_add_real_data_test(<name> <sources>...): as above, on ../shared/data; every test case
# is reported as skipped, with the reason, when that folder is absent.
function(qaview_add_real_data_test name)
  qaview_check_test_names(${ARGN})
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:qaview_catch_main_real_data>
                 $<TARGET_OBJECTS:qaview_catch_impl>)
  target_link_libraries(${name} PRIVATE qaview::qaview Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE QAVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QAVIEW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  qaview_set_warnings(${name})
  qaview_test_optimisation(${name})
  qaview_register_tests(${name} 900 SKIP_RETURN_CODE 77)
endfunction()

# qaview_link_example_building(<target>): the example building generator for a test (the library
# examples/building builds, or its sources when QAVIEW_BUILD_EXAMPLES is OFF), with its data folder.
function(qaview_link_example_building target)
  if(TARGET qaview_example_building)
    target_link_libraries(${target} PRIVATE qaview_example_building)
  else()
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/examples/building/building_generator.cpp
                                     ${PROJECT_SOURCE_DIR}/examples/building/ground_truth.cpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/examples/building)
    target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  target_compile_definitions(${target} PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endfunction()

# One folder per module; each lists its test executables explicitly:
#   qaview_add_test(test_<module>_<name> test_<name>.cpp)        unit tests
#   qaview_add_real_data_test(<module>_real_<name> real_<name>.cpp)   tests on ../shared/data
foreach(module core render world topology visibility language base pipeline execution sim session memory serve experiment
       tools examples hostile)
  add_subdirectory(${module})
endforeach()

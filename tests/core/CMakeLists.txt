# Tests of the core module.
qaview_add_test(test_core_output_set test_output_set.cpp)
qaview_add_test(test_core_progress test_progress.cpp)
qaview_add_test(test_core_errors test_errors.cpp)
qaview_add_test(test_core_yaml_fields test_yaml_fields.cpp)
qaview_add_test(test_core_sqlite test_sqlite.cpp)

# The umbrella header names every public header (a new header is not forgotten in it).
add_test(NAME core_umbrella_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/umbrella_header.cmake)
set_tests_properties(core_umbrella_header PROPERTIES TIMEOUT 60)
target_link_libraries(test_core_yaml_fields PRIVATE yaml-cpp)
target_link_libraries(test_core_sqlite PRIVATE SQLite::SQLite3)

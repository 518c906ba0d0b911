# Tests of the serve module: the queue and the API's handlers without sockets, the server over
# loopback (a scripted robot, and the simulated one on the example building), a small load test.
qaview_add_test(test_serve_queue test_queue.cpp)
qaview_add_test(test_serve_api test_api.cpp)
qaview_link_example_building(test_serve_api)
qaview_add_test(test_serve_http test_http.cpp)
qaview_link_example_building(test_serve_http)
target_link_libraries(test_serve_http PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
if(TARGET qaview-serve)
  qaview_add_test(test_serve_tool test_tool.cpp)
  qaview_link_example_building(test_serve_tool)
  target_link_libraries(test_serve_tool PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
  target_compile_definitions(test_serve_tool PRIVATE QAVIEW_SERVE_EXE="$<TARGET_FILE:qaview-serve>")
  add_dependencies(test_serve_tool qaview-serve)
endif()
# The page in headless Chromium (its own main: exit code 77 = skipped when chromium or
# chromedriver is missing; screenshots serve-browser*.png in the build folder).
qaview_check_test_names(test_browser.cpp)
add_executable(test_serve_browser test_browser.cpp $<TARGET_OBJECTS:qaview_catch_impl>)
target_link_libraries(test_serve_browser PRIVATE qaview::qaview Catch2::Catch2 PkgConfig::HTTPLIB
                                                 nlohmann_json::nlohmann_json)
target_include_directories(test_serve_browser PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(test_serve_browser PRIVATE QAVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      QAVIEW_BINARY_DIR="${PROJECT_BINARY_DIR}")
qaview_set_warnings(test_serve_browser)
qaview_link_example_building(test_serve_browser)
catch_discover_tests(test_serve_browser TEST_PREFIX "test_serve_browser:" EXTRA_ARGS --warn NoTests
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
qaview_add_test(test_serve_memory_link test_memory_link.cpp)
qaview_link_example_building(test_serve_memory_link)
target_link_libraries(test_serve_memory_link PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
qaview_add_test(test_serve_load test_load.cpp)
qaview_link_example_building(test_serve_load)
target_link_libraries(test_serve_load PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)

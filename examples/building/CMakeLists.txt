# The example office floor: a small library with the layout (used by the tests and benchmarks)
# and the thin generator program qaview-make-building (built into <build>/examples/).
add_library(qaview_example_building STATIC building_generator.cpp ground_truth.cpp)
target_link_libraries(qaview_example_building PUBLIC qaview::qaview PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(qaview_example_building PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(qaview_example_building PROPERTIES POSITION_INDEPENDENT_CODE ON)
qaview_set_warnings(qaview_example_building)

if(TARGET qaview_tool_support)
  add_executable(qaview-make-building main.cpp)
  target_link_libraries(qaview-make-building PRIVATE qaview_example_building qaview_tool_support)
  target_compile_definitions(qaview-make-building PRIVATE
    QAVIEW_EXAMPLE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(qaview-make-building PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  qaview_set_warnings(qaview-make-building)
endif()

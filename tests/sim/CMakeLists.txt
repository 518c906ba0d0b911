# Tests of the sim module (hand-made worlds in sim_scenes.hpp; the example building where noted).
qaview_add_test(test_sim_truth_labels test_truth_labels.cpp)
qaview_add_test(test_sim_depth_camera test_depth_camera.cpp)
qaview_add_test(test_sim_rgb_camera test_rgb_camera.cpp)
qaview_add_test(test_sim_grid_planner test_grid_planner.cpp)
qaview_add_test(test_sim_simulation test_simulation.cpp)
qaview_add_test(test_sim_example_drive test_example_drive.cpp)

# The tests on the example building link its generator (or compile it in without the examples).
foreach(t test_sim_depth_camera test_sim_example_drive)
  if(TARGET qaview_example_building)
    target_link_libraries(${t} PRIVATE qaview_example_building)
  else()
    target_sources(${t} PRIVATE ${PROJECT_SOURCE_DIR}/examples/building/building_generator.cpp
                                ${PROJECT_SOURCE_DIR}/examples/building/ground_truth.cpp)
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/examples/building)
    target_link_libraries(${t} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  target_compile_definitions(${t} PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endforeach()

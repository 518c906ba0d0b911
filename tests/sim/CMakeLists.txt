# Tests of the sim module (hand-made worlds in sim_scenes.hpp; the example building where noted).
qaview_add_test(test_sim_truth_labels test_truth_labels.cpp)
qaview_add_test(test_sim_depth_camera test_depth_camera.cpp)
qaview_add_test(test_sim_rgb_camera test_rgb_camera.cpp)
qaview_add_test(test_sim_grid_planner test_grid_planner.cpp)
qaview_add_test(test_sim_obstacle_columns test_obstacle_columns.cpp)
qaview_add_test(test_sim_simulation test_simulation.cpp)
qaview_add_test(test_sim_label_detector test_label_detector.cpp)
qaview_add_test(test_sim_example_drive test_example_drive.cpp)

# The tests on the example building link its generator.
qaview_link_example_building(test_sim_depth_camera)
qaview_link_example_building(test_sim_example_drive)
qaview_link_example_building(test_sim_label_detector)

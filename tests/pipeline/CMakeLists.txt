# Tests of the pipeline module (on the example building written to a temporary folder).
qaview_add_test(test_pipeline_answer test_answer.cpp)
qaview_link_example_building(test_pipeline_answer)
qaview_add_real_data_test(pipeline_real_scene_octomap real_scene_octomap.cpp)
qaview_add_real_data_test(pipeline_real_rotated_map real_rotated_map.cpp)

# Tests of the experiment module: the judge on hand-made label images and small true worlds, and
# a CI-sized Experiment I (a few short runs of the bench's scenarios on the example building).
qaview_add_test(test_experiment_judge test_judge.cpp)
target_include_directories(test_experiment_judge PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
qaview_add_test(test_experiment_small_experiment test_small_experiment.cpp)
target_sources(test_experiment_small_experiment PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/answering/scenarios.cpp)
qaview_link_example_building(test_experiment_small_experiment)
target_include_directories(test_experiment_small_experiment PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/answering)
target_link_libraries(test_experiment_small_experiment PRIVATE nlohmann_json::nlohmann_json)
qaview_add_test(test_experiment_nearest test_nearest.cpp)
target_include_directories(test_experiment_nearest PRIVATE ${PROJECT_SOURCE_DIR}/tests/execution)

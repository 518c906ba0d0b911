# Tests of the experiment module: the judge on hand-made label images and small true worlds.
qaview_add_test(test_experiment_judge test_judge.cpp)
target_include_directories(test_experiment_judge PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)

# Tests of the core module.
qaview_add_test(test_core_atomic_file test_atomic_file.cpp)

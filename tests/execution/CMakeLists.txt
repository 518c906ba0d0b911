# Tests of the execution module.
qaview_add_test(test_execution_robot test_robot.cpp)
qaview_add_test(test_execution_executor test_executor.cpp)
qaview_link_example_building(test_execution_executor)

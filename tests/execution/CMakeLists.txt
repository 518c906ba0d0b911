# Tests of the execution module.
qaview_add_test(test_execution_robot test_robot.cpp)

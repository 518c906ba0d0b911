# Tests of the session module: the closed loop driving the simulated robot in the example
# building's ground truth.
qaview_add_test(test_session_session test_session.cpp)
qaview_link_example_building(test_session_session)

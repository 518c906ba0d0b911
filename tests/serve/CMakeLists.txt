# Tests of the serve module: the queue and the API's handlers without sockets, the server over
# loopback (a scripted robot, and the simulated one on the example building), a small load test.
qaview_add_test(test_serve_queue test_queue.cpp)
qaview_add_test(test_serve_api test_api.cpp)
qaview_link_example_building(test_serve_api)
qaview_add_test(test_serve_http test_http.cpp)
qaview_link_example_building(test_serve_http)
target_link_libraries(test_serve_http PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)

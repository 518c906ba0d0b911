# Tests of the base module: loading a scene, and a query's one parse (on the example building
# written to a temporary folder).
qaview_add_test(test_base_scene test_scene.cpp)
qaview_link_example_building(test_base_scene)
qaview_add_test(test_base_query test_query.cpp)
qaview_link_example_building(test_base_query)

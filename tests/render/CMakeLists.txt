# Tests of the render module.
qaview_add_test(test_render_image test_image.cpp)
qaview_add_test(test_render_map_render test_map_render.cpp)


# Tests of the memory module: the image memory and its crash safety, recording, patrols and recall.
qaview_add_test(test_memory_image_memory test_image_memory.cpp)
qaview_add_test(test_memory_crash test_memory_crash.cpp)
qaview_add_test(test_memory_recorder test_recorder.cpp)
qaview_add_test(test_memory_recall test_recall.cpp)
qaview_link_example_building(test_memory_recall)

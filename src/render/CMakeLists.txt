target_sources(qaview PRIVATE ${CMAKE_CURRENT_LIST_DIR}/image.cpp)

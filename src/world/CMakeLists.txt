# Sources of the world module (every .cpp in this folder and its detail/ subfolder).
file(GLOB qaview_world_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp ${CMAKE_CURRENT_LIST_DIR}/detail/*.cpp)
target_sources(qaview PRIVATE ${qaview_world_sources})

# Sources of the render module (every .cpp in this folder and its detail/ subfolder).
file(GLOB qaview_render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp ${CMAKE_CURRENT_LIST_DIR}/detail/*.cpp)
target_sources(qaview PRIVATE ${qaview_render_sources})

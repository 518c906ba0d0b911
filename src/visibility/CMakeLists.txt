# Sources of the visibility module (every .cpp in this folder and its detail/ subfolder).
file(GLOB qaview_visibility_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp ${CMAKE_CURRENT_LIST_DIR}/detail/*.cpp)
target_sources(qaview PRIVATE ${qaview_visibility_sources})

# Sources of the render module (RGB images and PNG output). List every file: a typo fails the build.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/image.cpp
  ${CMAKE_CURRENT_LIST_DIR}/map_render.cpp
  ${CMAKE_CURRENT_LIST_DIR}/world_summary.cpp
)

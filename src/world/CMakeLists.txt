# Sources of the world module (W = (M2D, MS, D) and M3D). List every file: a typo fails the build.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/camera.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/geometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/information_field.cpp
  ${CMAKE_CURRENT_LIST_DIR}/knowledge_base.cpp
  ${CMAKE_CURRENT_LIST_DIR}/knowledge_base_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/occupancy_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/octree_projection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prior.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rasterize.cpp
  ${CMAKE_CURRENT_LIST_DIR}/semantic_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/voxel_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/world.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/batch_insert.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/image_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/map_pixels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/polygon_validation.cpp
)
# IMDF import (include/qaview/world/imdf.hpp): the imdf component qaview::imdf, with PROJ
# (src/CMakeLists.txt); detail/local_projection.hpp is its own.
if(QAVIEW_WITH_IMDF)
  target_sources(qaview_imdf PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/imdf.cpp
    ${CMAKE_CURRENT_LIST_DIR}/imdf_anchor.cpp
  )
  target_link_libraries(qaview_imdf PRIVATE PROJ::proj yaml-cpp nlohmann_json::nlohmann_json)
endif()

# Sources of the visibility module (ray casting and viewpoint scoring). List every file: a typo fails the build.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/camera_rays.cpp
  ${CMAKE_CURRENT_LIST_DIR}/embree_ray_caster.cpp
  ${CMAKE_CURRENT_LIST_DIR}/octomap_ray_caster.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ray_caster.cpp
  ${CMAKE_CURRENT_LIST_DIR}/score_figure.cpp
  ${CMAKE_CURRENT_LIST_DIR}/score_ranking.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewpoint_scorer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/cast_units.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/field_table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/incremental_update.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/interest.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/visibility_index.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/voxel_chunks.cpp
)

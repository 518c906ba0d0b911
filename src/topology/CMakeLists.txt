# Sources of the topology module (places and viewpoints by Gibbs sampling). List every file: a typo fails the build.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/distance_fields.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gibbs_params.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gibbs_sampler.cpp
  ${CMAKE_CURRENT_LIST_DIR}/potentials.cpp
  ${CMAKE_CURRENT_LIST_DIR}/topological_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/topology_stats.cpp
  ${CMAKE_CURRENT_LIST_DIR}/topomap_builder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/topomap_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/topomap_render.cpp
)

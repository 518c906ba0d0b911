# Tests of the topology module.
qaview_add_test(test_topology_distance_fields test_distance_fields.cpp)
qaview_add_test(test_topology_gibbs_sampler test_gibbs_sampler.cpp)
qaview_add_test(test_topology_potentials test_potentials.cpp)
qaview_add_test(test_topology_topological_map test_topological_map.cpp)
qaview_add_test(test_topology_topomap test_topomap.cpp)
qaview_add_real_data_test(topology_real_topological_map real_topological_map.cpp)
qaview_add_real_data_test(topology_real_topomap real_topomap.cpp)

# qaview-topomap end to end on a small map: every output is written, and a failing run writes none.
if(TARGET qaview-topomap)
  add_test(NAME tool_qaview_topomap
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:qaview-topomap> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tool_qaview_topomap
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_topomap_tool.cmake)
  set_tests_properties(tool_qaview_topomap PROPERTIES TIMEOUT 300)
endif()

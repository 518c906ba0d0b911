# qaview-topomap end to end on a small map: every output is written, and a failing run writes none.
if(TARGET qaview-topomap)
  add_test(NAME tool_qaview_topomap
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:qaview-topomap> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tool_qaview_topomap
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_topomap_tool.cmake)
  set_tests_properties(tool_qaview_topomap PROPERTIES TIMEOUT 300)
endif()

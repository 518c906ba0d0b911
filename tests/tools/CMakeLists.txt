# Tests that run the built qaview-* tools (skipped when QAVIEW_BUILD_TOOLS is OFF).

if(TARGET qaview-kb)
  add_test(NAME tools_qaview_kb
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_KB=$<TARGET_FILE:qaview-kb> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-kb
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_kb_test.cmake)
  set_tests_properties(tools_qaview_kb PROPERTIES TIMEOUT 120)
endif()

if(TARGET qaview-prior AND TARGET qaview-kb)
  add_test(NAME tools_qaview_prior
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_PRIOR=$<TARGET_FILE:qaview-prior> -DQAVIEW_KB=$<TARGET_FILE:qaview-kb>
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-prior -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_prior_test.cmake)
  set_tests_properties(tools_qaview_prior PROPERTIES TIMEOUT 120)
endif()

if(TARGET qaview-render AND TARGET qaview-make-building)
  add_test(NAME tools_qaview_render
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_RENDER=$<TARGET_FILE:qaview-render>
            -DMAKE_BUILDING=$<TARGET_FILE:qaview-make-building> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-render
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_render_test.cmake)
  set_tests_properties(tools_qaview_render PROPERTIES TIMEOUT 300)
endif()

if(TARGET qaview-patrol AND TARGET qaview-recall AND TARGET qaview-make-building)
  add_test(NAME tools_qaview_memory
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_PATROL=$<TARGET_FILE:qaview-patrol> -DQAVIEW_RECALL=$<TARGET_FILE:qaview-recall>
            -DMAKE_BUILDING=$<TARGET_FILE:qaview-make-building> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-memory
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_memory_test.cmake)
  set_tests_properties(tools_qaview_memory PROPERTIES TIMEOUT 300)
endif()

if(TARGET qaview-ask AND TARGET qaview-make-building)
  add_test(NAME tools_qaview_ask
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_ASK=$<TARGET_FILE:qaview-ask> -DMAKE_BUILDING=$<TARGET_FILE:qaview-make-building>
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-ask -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_ask_test.cmake)
  set_tests_properties(tools_qaview_ask PROPERTIES TIMEOUT 300)
endif()

if(TARGET qaview-ask AND TARGET qaview-patrol AND TARGET qaview-recall AND TARGET qaview-serve AND TARGET qaview-render)
  add_test(NAME tools_qaview_seed
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_ASK=$<TARGET_FILE:qaview-ask> -DQAVIEW_PATROL=$<TARGET_FILE:qaview-patrol>
            -DQAVIEW_RECALL=$<TARGET_FILE:qaview-recall> -DQAVIEW_SERVE=$<TARGET_FILE:qaview-serve>
            -DQAVIEW_RENDER=$<TARGET_FILE:qaview-render>
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-seed -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_seed_test.cmake)
  set_tests_properties(tools_qaview_seed PROPERTIES TIMEOUT 120)
endif()

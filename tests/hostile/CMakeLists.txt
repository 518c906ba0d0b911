# The hostile-input suite (issue 15): scripts that run the built tools on bad inputs and check the
# exit code, the message, that nothing was written and no input changed (hostile_tools.sh), and
# that Ctrl-C stops a long run within a second with no output (hostile_cancel.sh); the image
# memory's cases (issue 27) as a library test (test_hostile_memory.cpp).
qaview_add_test(test_hostile_memory test_hostile_memory.cpp)
target_link_libraries(test_hostile_memory PRIVATE SQLite::SQLite3)
set(_tools qaview-ask qaview-import-imdf qaview-info qaview-kb qaview-parse qaview-prior qaview-render qaview-score
           qaview-topomap)
set(_have_tools TRUE)
foreach(t ${_tools})
  if(NOT TARGET ${t})
    set(_have_tools FALSE)
  endif()
endforeach()
find_program(QAVIEW_BASH bash)
if(_have_tools AND QAVIEW_BASH)
  add_test(NAME hostile_tools
    COMMAND ${QAVIEW_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_tools.sh $<TARGET_FILE_DIR:qaview-score>
            ${CMAKE_CURRENT_BINARY_DIR}/tools)
  set_tests_properties(hostile_tools PROPERTIES TIMEOUT 600)
  add_test(NAME hostile_cancel
    COMMAND ${QAVIEW_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_cancel.sh $<TARGET_FILE_DIR:qaview-score>
            ${CMAKE_CURRENT_BINARY_DIR}/cancel ${PROJECT_SOURCE_DIR}/../shared/data)
  # Timing test: alone, so that other tests do not steal the cores it measures.
  set_tests_properties(hostile_cancel PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

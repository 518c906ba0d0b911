# Sources of the execution module (the robot interfaces and the closed loop over them).
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/detection_area.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detector.cpp
  ${CMAKE_CURRENT_LIST_DIR}/executor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frame_insert.cpp
  ${CMAKE_CURRENT_LIST_DIR}/live_scorer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/look.cpp
  ${CMAKE_CURRENT_LIST_DIR}/looking.cpp
  ${CMAKE_CURRENT_LIST_DIR}/presence.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trace.cpp
)

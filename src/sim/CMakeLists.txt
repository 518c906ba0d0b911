# Sources of the sim module: a simulated robot with depth and colour cameras in a true world,
# implementing the execution module's robot interfaces.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/truth_labels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/truth_labels_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/true_world.cpp
  ${CMAKE_CURRENT_LIST_DIR}/truth_files.cpp
  ${CMAKE_CURRENT_LIST_DIR}/depth_camera.cpp
  ${CMAKE_CURRENT_LIST_DIR}/rgb_camera.cpp
  ${CMAKE_CURRENT_LIST_DIR}/label_detector.cpp
  ${CMAKE_CURRENT_LIST_DIR}/grid_planner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obstacle_columns.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_robot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robot_view.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/pinhole_rays.cpp
)

# Sources of the session module: a robot (the caller's or a simulated one), its scene and the
# closed loop, wired together — the one call behind qaview-ask, the experiments and the server.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/memory_link.cpp
  ${CMAKE_CURRENT_LIST_DIR}/session.cpp
)

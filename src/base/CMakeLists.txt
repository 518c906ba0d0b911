# Sources of the base module (the shared vocabulary below the facade: the scene, the query and
# its one parse, how descriptors combine, the scene's information fields).
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/combination.cpp
  ${CMAKE_CURRENT_LIST_DIR}/query.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_field.cpp
)

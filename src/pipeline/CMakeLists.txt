# Sources of the pipeline module (the facade: question → descriptors → fields → scores, one call).
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/answer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/answer_json.cpp
)

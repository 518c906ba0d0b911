# Sources of the core module (errors, progress/cancel, atomic file output, the SQLite helper). List every file: a typo fails the build.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/atomic_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/output_set.cpp
  ${CMAKE_CURRENT_LIST_DIR}/progress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/validation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/sqlite.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/json_input.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/text_input.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/yaml_fields.cpp
)

# Sources of the language module (questions to descriptors z = (l, t)). List every file: a typo fails the build.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/corpus.cpp
  ${CMAKE_CURRENT_LIST_DIR}/json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/question_parser.cpp
  ${CMAKE_CURRENT_LIST_DIR}/similarity.cpp
  ${CMAKE_CURRENT_LIST_DIR}/text.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/chunker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/location_grounding.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/name_similarity.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/parse_tree.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/parser_tables.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/relation_templates.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/resolver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/target_grounding.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/wordnet.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/wordnet_targets.cpp
)

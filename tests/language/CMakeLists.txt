# Tests of the language module.
qaview_add_test(test_language_chunker test_chunker.cpp)
qaview_add_test(test_language_corpus test_corpus.cpp)
qaview_add_test(test_language_parse_tree test_parse_tree.cpp)
qaview_add_test(test_language_parser_tables test_parser_tables.cpp)
qaview_add_test(test_language_question_parser test_question_parser.cpp)
qaview_add_test(test_language_relation_templates test_relation_templates.cpp)
qaview_add_test(test_language_resolver test_resolver.cpp)
qaview_add_test(test_language_text test_text.cpp)

# Extra tests of the language module: the qaview-parse tool.
if(TARGET qaview-parse AND TARGET qaview-kb)
  add_test(NAME tools_qaview_parse
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_PARSE=$<TARGET_FILE:qaview-parse> -DQAVIEW_KB=$<TARGET_FILE:qaview-kb>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-parse
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_parse_test.cmake)
  set_tests_properties(tools_qaview_parse PROPERTIES TIMEOUT 120)
endif()

# Tests of the language module.
qaview_add_test(test_language_asker test_asker.cpp)
qaview_add_test(test_language_chunker test_chunker.cpp)
qaview_add_test(test_language_corpus test_corpus.cpp)
qaview_add_test(test_language_parse_tree test_parse_tree.cpp)
qaview_add_test(test_language_parser_tables test_parser_tables.cpp)
qaview_add_test(test_language_phenomena test_phenomena.cpp)
qaview_add_test(test_language_question_parser test_question_parser.cpp)
qaview_add_test(test_language_relation_templates test_relation_templates.cpp)
qaview_add_test(test_language_resolver test_resolver.cpp)
qaview_add_test(test_language_text test_text.cpp)

# Tests that need the WordNet 3.0 data (Debian wordnet-base): every case reports skipped, with
# the reason, when /usr/share/wordnet is absent (their main exits with 77).
add_library(qaview_catch_main_wordnet OBJECT catch_main_wordnet.cpp)
target_include_directories(qaview_catch_main_wordnet PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
function(qaview_add_wordnet_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:qaview_catch_main_wordnet> $<TARGET_OBJECTS:qaview_catch_impl>)
  target_link_libraries(${name} PRIVATE qaview::qaview Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE QAVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  qaview_set_warnings(${name})
  qaview_register_tests(${name} 600 SKIP_RETURN_CODE 77)
endfunction()
qaview_add_wordnet_test(test_language_corpus_wordnet test_corpus_wordnet.cpp)
qaview_add_wordnet_test(test_language_wordnet test_wordnet.cpp)

# Extra tests of the language module: the qaview-parse tool.
if(TARGET qaview-parse AND TARGET qaview-kb)
  add_test(NAME tools_qaview_parse
    COMMAND ${CMAKE_COMMAND} -DQAVIEW_PARSE=$<TARGET_FILE:qaview-parse> -DQAVIEW_KB=$<TARGET_FILE:qaview-kb>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qaview-parse
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qaview_parse_test.cmake)
  set_tests_properties(tools_qaview_parse PROPERTIES TIMEOUT 120)
endif()

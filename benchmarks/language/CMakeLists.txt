# The language benchmark: parsing throughput of qaview::language::QuestionParser (one core,
# after construction; construction and the WordNet load timed apart) on the development corpus,
# with and without the WordNet step (time and, on all three corpora, quality), against the
# baseline in the same run: CMU
# link-grammar (Debian liblink-grammar-dev, used here only; the library does not depend on it)
# parsing the same questions, with its complete-linkage and spelling-guess rates.
# Run: <build>/benchmarks/language/bench_parse [--repeats N] [--json OUT.json] [--corpus QUESTIONS.json]
# Reference result: reference.json beside this file, figures in README.md.
qaview_add_benchmark(bench_parse bench_parse.cpp)
target_link_libraries(bench_parse PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(bench_parse PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data"
  QAVIEW_CORPUS="${PROJECT_SOURCE_DIR}/examples/corpus/questions.json"
  QAVIEW_HELDOUT_DIR="${PROJECT_SOURCE_DIR}/examples/corpus/heldout"
  QAVIEW_CLINIC_DIR="${PROJECT_SOURCE_DIR}/examples/corpus/heldout-clinic")
find_path(QAVIEW_LINK_GRAMMAR_INCLUDE link-grammar/link-includes.h)
find_library(QAVIEW_LINK_GRAMMAR_LIBRARY link-grammar)
if(QAVIEW_LINK_GRAMMAR_INCLUDE AND QAVIEW_LINK_GRAMMAR_LIBRARY)
  target_include_directories(bench_parse PRIVATE ${QAVIEW_LINK_GRAMMAR_INCLUDE})
  target_link_libraries(bench_parse PRIVATE ${QAVIEW_LINK_GRAMMAR_LIBRARY})
  target_compile_definitions(bench_parse PRIVATE QAVIEW_HAVE_LINK_GRAMMAR)
else()
  message(STATUS "qaview: link-grammar not found (liblink-grammar-dev): bench_parse runs without its baseline")
endif()

# Experiment I in simulation (issue #11): the paper's five questions over ground-truth worlds,
# qaview's loop against prior-only, nearest and the oracle, each image judged from the truth.
# Run: <build>/benchmarks/answering/bench_answering [--runs-per-question N] [--first-seed K]
#      [--json OUT.json] [--figures DIR]
# Results and figures: README.md beside this file.
if(TARGET qaview_example_building)
  qaview_add_benchmark(bench_answering bench_answering.cpp scenarios.cpp report.cpp figures.cpp)
  target_link_libraries(bench_answering PRIVATE qaview_example_building nlohmann_json::nlohmann_json qaview_allocator)
  target_compile_definitions(bench_answering PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

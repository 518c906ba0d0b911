# The memory's benchmark (recording cost per frame, recall over a large memory, bytes per image)
# and Experiment II (the paper's four retrospective cases on the example building).
# Run: <build>/benchmarks/memory/bench_memory [--json OUT.json]
#      <build>/benchmarks/memory/experiment_ii [--out DIR] [--seed N]
#      <build>/benchmarks/memory/simulated_day [--out DIR] [--seed N] [--hours H] [--every MINUTES]
# Figures and results: README.md beside this file.
if(TARGET qaview_example_building)
  qaview_add_benchmark(bench_memory bench_memory.cpp)
  target_link_libraries(bench_memory PRIVATE qaview_example_building nlohmann_json::nlohmann_json TBB::tbb)
  target_compile_definitions(bench_memory PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
  qaview_add_benchmark(experiment_ii experiment_ii.cpp)
  target_link_libraries(experiment_ii PRIVATE qaview_example_building nlohmann_json::nlohmann_json)
  target_compile_definitions(experiment_ii PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
  qaview_add_benchmark(simulated_day simulated_day.cpp)
  target_link_libraries(simulated_day PRIVATE qaview_example_building nlohmann_json::nlohmann_json)
  target_compile_definitions(simulated_day PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

# The closed loop's benchmark: per-frame integration and re-estimation against a from-scratch
# re-score and OctoMap's insertPointCloud on frames recorded from a simulated run, the whole
# run's wall time, and the growth at 4x and 16x the building.
# Run: <build>/benchmarks/execution/bench_execution [--json OUT.json]
# Reference result: reference.json beside this file; figures in README.md.
if(TARGET qaview_example_building)
  qaview_add_benchmark(bench_execution bench_execution.cpp full_rate.cpp replay.cpp)
  target_link_libraries(bench_execution PRIVATE qaview_example_building nlohmann_json::nlohmann_json TBB::tbb)
  target_compile_definitions(bench_execution PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

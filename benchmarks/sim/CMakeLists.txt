# The simulator benchmark: depth frame, colour image with labels, path plan, simulated seconds
# per wall second, each against a baseline measured in the same run (castRay, Dijkstra).
# Run: <build>/benchmarks/sim/bench_sim [--repeats N] [--json OUT.json]
# Reference result: reference.json beside this file; figures in README.md.
if(TARGET qaview_example_building)
  qaview_add_benchmark(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE qaview_example_building nlohmann_json::nlohmann_json TBB::tbb)
  target_compile_definitions(bench_sim PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

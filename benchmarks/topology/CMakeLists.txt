# The topology benchmark: library sampler vs the naive reference sampler (the baseline, kept here),
# complete-map time, quality vs the original system, and scaling with area.
# Run: <build>/benchmarks/topology/bench_topology [--naive-sweeps N] [--repeats N] [--json OUT.json]
# Reference result: reference.json beside this file.
qaview_add_benchmark(bench_topology bench_topology.cpp naive_sampler.cpp)
target_link_libraries(bench_topology PRIVATE nlohmann_json::nlohmann_json)
if(TARGET qaview_example_building)
  target_link_libraries(bench_topology PRIVATE qaview_example_building)
  target_compile_definitions(bench_topology PRIVATE QAVIEW_HAVE_EXAMPLE_BUILDING
    QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

# The visibility benchmark: OctoMap castRay (the baseline, on a sample, extrapolated) against the
# Embree caster and the scorer (per viewpoint, panoramic, index questions, incremental update),
# memory, and growth with building size on the example generator.
# Run: <build>/benchmarks/visibility/bench_visibility [--castray-every N] [--json OUT.json]
# Reference result: reference.json beside this file.
qaview_add_benchmark(bench_visibility bench_visibility.cpp)
target_link_libraries(bench_visibility PRIVATE nlohmann_json::nlohmann_json TBB::tbb)
if(TARGET qaview_example_building)
  target_link_libraries(bench_visibility PRIVATE qaview_example_building)
  target_compile_definitions(bench_visibility PRIVATE QAVIEW_HAVE_EXAMPLE_BUILDING
    QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

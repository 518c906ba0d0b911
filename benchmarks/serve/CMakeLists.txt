# The server's benchmark: status requests under the issue's load (200 clients holding event
# streams and polling while 50 questions are answered) against one client on an idle server.
# Run: <build>/benchmarks/serve/bench_serve [--clients N] [--questions N] [--interval-ms N] [--json OUT.json]
# Reference result: reference.json beside this file; figures in README.md.
if(NOT TARGET qaview::serve)
  message(STATUS "qaview: bench_serve skipped (QAVIEW_WITH_SERVE=OFF)")
elseif(TARGET qaview_example_building)
  qaview_add_benchmark(bench_serve bench_serve.cpp)
  target_link_libraries(bench_serve PRIVATE qaview::serve qaview_example_building nlohmann_json::nlohmann_json
                                            PkgConfig::HTTPLIB)
  target_include_directories(bench_serve PRIVATE ${PROJECT_SOURCE_DIR}/tests/serve)
  target_compile_definitions(bench_serve PRIVATE QAVIEW_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/building/data")
endif()

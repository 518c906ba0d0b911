# A consumer of an INSTALLED qaview that asks for the components as well as the core:
#   cmake -S examples/consumers/serve_imdf -B build-consumer -DCMAKE_PREFIX_PATH=<qaview install prefix>
#   cmake --build build-consumer && build-consumer/qaview-consumer-serve-imdf
# find_package(qaview) alone gives the core, qaview::qaview (examples/embed is such a consumer);
# each component brings its own dependencies (serve: cpp-httplib, imdf: PROJ).
cmake_minimum_required(VERSION 3.20)
project(qaview_consumer_serve_imdf LANGUAGES CXX)

find_package(qaview REQUIRED COMPONENTS serve imdf)

add_executable(qaview-consumer-serve-imdf main.cpp)
target_link_libraries(qaview-consumer-serve-imdf PRIVATE qaview::serve qaview::imdf)
target_compile_features(qaview-consumer-serve-imdf PRIVATE cxx_std_20)

cmake_minimum_required(VERSION 3.20)
project(qaview VERSION 0.1.0 DESCRIPTION "Choose the camera viewpoint that answers a question about a building" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QAVIEW_BUILD_TOOLS "Build the qaview-* command-line tools" ON)
option(QAVIEW_BUILD_TESTS "Build the Catch2 test suite" ON)
option(QAVIEW_BUILD_EXAMPLES "Build the example-building generator" ON)
option(QAVIEW_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(QAVIEW_BUILD_FUZZERS "Build libFuzzer targets (needs clang and QAVIEW_SANITIZE)" OFF)
option(BUILD_SHARED_LIBS "Build qaview as a shared library" ON)
option(QAVIEW_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# The library's components (find_package(qaview COMPONENTS serve imdf)), each its own target
# beside the core qaview::qaview, with its own dependencies (cmake/dependencies.txt). OFF leaves
# one out, and the tools, tests and benchmarks that use it are skipped.
option(QAVIEW_WITH_SERVE "Build the serve component qaview::serve (the web server; needs cpp-httplib)" ON)
option(QAVIEW_WITH_IMDF "Build the imdf component qaview::imdf (IMDF import; needs PROJ)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(qaviewDependencies)
include(qaviewWarnings)
include(GNUInstallDirs)

if(QAVIEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzz targets live in the sanitizer build, beside the tests: one build of the library for
# both. Only the parsers' sources get libFuzzer's coverage instrumentation (src/CMakeLists.txt),
# so the tests run at the sanitizers' speed; the sanitizer runtime answers the coverage hooks
# in the test executables.
if(QAVIEW_BUILD_FUZZERS AND NOT QAVIEW_SANITIZE)
  message(FATAL_ERROR "qaview: QAVIEW_BUILD_FUZZERS needs QAVIEW_SANITIZE=ON (cmake/scripts/fuzz.sh sets both)")
endif()

add_subdirectory(src)

if(QAVIEW_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(QAVIEW_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(QAVIEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QAVIEW_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(QAVIEW_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(qaviewInstall)

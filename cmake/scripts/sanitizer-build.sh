#!/usr/bin/env bash
# Configures (once) and builds the sanitizer build in build-asan/: ASan + UBSan at -O1 -g1, the
# tests and tools, no benchmarks. With clang (installed by install-deps.sh unless
# QAVIEW_WITH_CLANG=0) it is a clang build that also holds the libFuzzer targets (fuzz.sh runs
# them), so the library is compiled once for both; with g++ only there are no fuzz targets.
# Prints the build folder. Used by test.sh --sanitize and fuzz.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build-asan"
# Before the compiler is chosen: on a fresh machine it installs clang (build.sh runs it again, a no-op).
bash "$here/install-deps.sh" >&2
# -O1 -g1 (line tables for the reports): compiles 2-2.3x faster than RelWithDebInfo's -O2 -g
# under the sanitizers (measured on viewpoint_scorer.cpp and semantic_map.cpp).
# One ctest test per test executable (tests/CMakeLists.txt, QAVIEW_TEST_PER_CASE): under the
# sanitizers, loading the example scene again for every test case took most of the suite's time.
args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DQAVIEW_SANITIZE=ON
  -DQAVIEW_BUILD_BENCHMARKS=OFF -DQAVIEW_TEST_PER_CASE=OFF)
# A configured folder keeps its compiler and options.
if [[ ! -f "$build/CMakeCache.txt" ]] && command -v clang++ >/dev/null; then
  export CC=clang CXX=clang++
  args+=(-DQAVIEW_BUILD_FUZZERS=ON)
fi
bash "$here/build.sh" "$build" "${args[@]}" >&2
echo "$build"

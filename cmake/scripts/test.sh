#!/usr/bin/env bash
# The README's test command: installs what is missing, configures, builds and runs every test.
# Usage: test.sh [--sanitize | --static]
#   --sanitize  ASan + UBSan build in build-asan/ (sanitizer-build.sh), every test
#   --static    BUILD_SHARED_LIBS=OFF build in build-static/: the library, installed into a
#               temporary prefix, and examples/embed built and run against it
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"
args=(-DCMAKE_BUILD_TYPE=Release)
case "${1:-}" in
  --sanitize)
    build=$(bash "$here/sanitizer-build.sh")
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # The whole main job runs in the Release suite (tests/examples); the fuzz targets in fuzz.sh.
    ctest --test-dir "$build" --output-on-failure --no-tests=error --parallel "$(nproc)" -LE whole_job
    exit 0
    ;;
  --static)
    build="$root/build-static"
    args=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF -DQAVIEW_BUILD_TESTS=OFF -DQAVIEW_BUILD_BENCHMARKS=OFF
      -DQAVIEW_BUILD_TOOLS=OFF -DQAVIEW_BUILD_EXAMPLES=OFF)
    bash "$here/build.sh" "$build" "${args[@]}"
    generator=$(sed -n 's/^CMAKE_GENERATOR:INTERNAL=//p' "$build/CMakeCache.txt")
    cmake -DBUILD_DIR="$build" -DSOURCE_DIR="$root" -DWORK_DIR="$build/embed-installed" -DCXX="$(command -v c++)" \
      -DBUILD_TYPE=Release -DGENERATOR="$generator" -P "$root/tests/examples/embed_installed.cmake"
    exit 0
    ;;
  "") ;;
  *) echo "usage: test.sh [--sanitize | --static]" >&2; exit 2 ;;
esac
bash "$here/build.sh" "$build" "${args[@]}"
ctest --test-dir "$build" --output-on-failure --no-tests=error --parallel "$(nproc)"

#!/usr/bin/env bash
# The README's test command: installs what is missing, configures, builds and runs every test.
# Usage: test.sh [--sanitize | --static]
#   --sanitize  ASan + UBSan build in build-asan/ (sanitizer-build.sh), every test
#   --static    static builds (BUILD_SHARED_LIBS=OFF), each installed into a temporary prefix with
#               consumers built and run against it (tests/examples/installed_consumer.cmake):
#               build-static/ (every component): examples/embed (the core) and
#               examples/consumers/serve_imdf (COMPONENTS serve imdf); build-static-core/
#               (QAVIEW_WITH_SERVE=OFF, QAVIEW_WITH_IMDF=OFF: no cpp-httplib, no PROJ):
#               examples/embed, whose link command and ldd name neither library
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
    static=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF -DQAVIEW_BUILD_TESTS=OFF -DQAVIEW_BUILD_BENCHMARKS=OFF
      -DQAVIEW_BUILD_TOOLS=OFF -DQAVIEW_BUILD_EXAMPLES=OFF)
    # consumer <build> <consumer> <libraries> [cmake -D args]: installed_consumer.cmake on that build.
    consumer() {
      local build=$1 name=$2 libraries=$3; shift 3
      local generator launcher=()
      generator=$(sed -n 's/^CMAKE_GENERATOR:INTERNAL=//p' "$build/CMakeCache.txt")
      # Through ccache as build.sh compiles: the consumers' objects are shared between the builds.
      command -v ccache >/dev/null && launcher=(-DLAUNCHER=ccache)
      CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}" \
        cmake -DBUILD_DIR="$build" -DSOURCE_DIR="$root" -DWORK_DIR="$build/consumer-${name//\//-}" \
        -DCXX="$(command -v c++)" -DBUILD_TYPE=Release -DGENERATOR="$generator" -DCONSUMER="$name" \
        -DLIBRARIES="$libraries" "${launcher[@]}" "$@" -P "$root/tests/examples/installed_consumer.cmake"
    }
    # The same compile commands as the Release build's library: ccache compiles them once.
    bash "$here/build.sh" "$root/build-static" "${static[@]}"
    consumer "$root/build-static" embed absent
    consumer "$root/build-static" consumers/serve_imdf present
    bash "$here/build.sh" "$root/build-static-core" "${static[@]}" -DQAVIEW_WITH_SERVE=OFF -DQAVIEW_WITH_IMDF=OFF
    consumer "$root/build-static-core" embed absent -DCORE_ONLY=ON
    exit 0
    ;;
  "") ;;
  *) echo "usage: test.sh [--sanitize | --static]" >&2; exit 2 ;;
esac
bash "$here/build.sh" "$build" "${args[@]}"
ctest --test-dir "$build" --output-on-failure --no-tests=error --parallel "$(nproc)"

#!/usr/bin/env bash
# The README's test command: installs what is missing, configures, builds and runs every test.
# Usage: test.sh [--sanitize]   (the sanitizer build goes to build-asan/)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"
args=(-DCMAKE_BUILD_TYPE=Release)
if [[ "${1:-}" == "--sanitize" ]]; then
  build="$root/build-asan"
  args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DQAVIEW_SANITIZE=ON -DQAVIEW_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
bash "$here/build.sh" "$build" "${args[@]}"
ctest --test-dir "$build" --output-on-failure --no-tests=error --parallel "$(nproc)"

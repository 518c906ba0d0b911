#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (when present) and runs each for a bounded time.
# Usage: fuzz.sh [seconds-per-target]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-30}
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found, skipping the fuzz targets" >&2
  exit 0
fi
build="$root/build-fuzz"
CC=clang CXX=clang++ bash "$here/build.sh" "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQAVIEW_BUILD_FUZZERS=ON \
  -DQAVIEW_BUILD_TESTS=ON -DQAVIEW_BUILD_TOOLS=OFF -DQAVIEW_BUILD_EXAMPLES=OFF -DQAVIEW_BUILD_BENCHMARKS=OFF
for fuzzer in "$build"/tests/fuzz/fuzz_*; do
  [[ -x "$fuzzer" ]] || continue
  name=$(basename "$fuzzer")
  corpus="$build/fuzz-corpus/$name"
  mkdir -p "$corpus"
  seeds="$root/tests/fuzz/corpus/${name#fuzz_}"
  echo "fuzz: $name for ${seconds}s" >&2
  "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 "$corpus" ${seeds:+$( [[ -d $seeds ]] && echo "$seeds")} 2>&1 | tail -n 3
  [[ ${PIPESTATUS[0]} -eq 0 ]] || { echo "fuzz: $name found a crash" >&2; exit 1; }
done
echo "fuzz: all targets ran clean" >&2

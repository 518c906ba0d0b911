#!/usr/bin/env bash
# Runs each libFuzzer target of the sanitizer build (sanitizer-build.sh, clang) for a bounded time.
# Usage: fuzz.sh [seconds-per-target]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-30}
build=$(bash "$here/sanitizer-build.sh")  # the fuzz targets are built there with clang
if ! compgen -G "$build/tests/fuzz/fuzz_*" >/dev/null; then
  echo "fuzz: no fuzz targets in $build (they need clang), skipping" >&2
  exit 0
fi
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One target per core at a time (each fuzzer is one process): the run takes seconds x targets / cores.
run_one() {
  local fuzzer=$1 name corpus seeds dirs
  name=$(basename "$fuzzer")
  corpus="$build/fuzz-corpus/$name"
  mkdir -p "$corpus"
  dirs=("$corpus")
  seeds="$root/tests/fuzz/corpus/${name#fuzz_}"
  [[ -d "$seeds" ]] && dirs+=("$seeds")
  echo "fuzz: $name for ${seconds}s" >&2
  if "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 "${dirs[@]}" >"$build/$name.log" 2>&1; then
    tail -n 2 "$build/$name.log" >&2
  else
    echo "fuzz: $name failed:" >&2
    tail -n 40 "$build/$name.log" >&2
    return 1
  fi
}
status=0
running=0
for fuzzer in "$build"/tests/fuzz/fuzz_*; do
  [[ -x "$fuzzer" && -f "$fuzzer" ]] || continue
  if ((running >= $(nproc))); then
    wait -n || status=1
    running=$((running - 1))
  fi
  run_one "$fuzzer" &
  running=$((running + 1))
done
while ((running > 0)); do
  wait -n || status=1
  running=$((running - 1))
done
[[ $status -eq 0 ]] && echo "fuzz: all targets ran clean" >&2
exit $status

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
status=0
for fuzzer in "$build"/tests/fuzz/fuzz_*; do
  [[ -x "$fuzzer" && -f "$fuzzer" ]] || continue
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
    status=1
  fi
done
[[ $status -eq 0 ]] && echo "fuzz: all targets ran clean" >&2
exit $status

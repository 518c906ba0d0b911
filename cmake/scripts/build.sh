#!/usr/bin/env bash
# Configures (once) and builds qaview into a build folder: build.sh <build-dir> [cmake args...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$1; shift
bash "$here/install-deps.sh"
generator=()
command -v ninja >/dev/null && [[ ! -f "$build/CMakeCache.txt" ]] && generator=(-G Ninja)
# ccache: the build folders (Release, static, sanitizers) share what compiles the same. Paths
# are hashed relative to the repository, so the Release and static builds' library objects
# (the same flags) are compiled once.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" "${generator[@]}" "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" --parallel "$(nproc)"

#!/usr/bin/env bash
# The README's first command: installs what is missing, builds qaview and runs the main job on the
# bundled example building (cmake/scripts/main-job.sh): example.sh ["QUESTION"]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"
bash "$here/build.sh" "$build" -DCMAKE_BUILD_TYPE=Release
bash "$here/main-job.sh" "$build" "$build/example-output" "$@"

#!/usr/bin/env bash
# The README's first command: builds qaview and runs the main job on the bundled example building.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"
bash "$here/build.sh" "$build" -DCMAKE_BUILD_TYPE=Release
out="$root/build/example-output"
mkdir -p "$out"
"$build/examples/qaview-make-building" --out "$out/building" --seed 1
"$build/tools/qaview-info" --world "$out/building/world.yaml" --png "$out/world.png" --prior "$out/prior.bt" --seed 1
echo "example outputs in $out" >&2

#!/usr/bin/env bash
# The README's main job on the example building: runs cmake/scripts/main-job.sh (what
# cmake/scripts/example.sh runs) and checks its outputs.
# main_job.sh <project source dir> <build dir> <work dir>
set -euo pipefail
source_dir=$1 build=$2 work=$3
make_building="$build/examples/qaview-make-building" info="$build/tools/qaview-info"
rm -rf "$work"
bash "$source_dir/cmake/scripts/main-job.sh" "$build" "$work" "Is there food in the kitchen?"
for f in floor.yaml floor.pgm floor.geojson knowledge.sqlite world.yaml truth.bt truth.json; do
  [[ -s "$work/building/$f" ]] || { echo "main_job: $f missing or empty" >&2; exit 1; }
done
for f in world.png prior.bt topomap.yaml topomap.png answer.json answer.png; do
  [[ -s "$work/$f" ]] || { echo "main_job: $f missing or empty" >&2; exit 1; }
done
grep -q '"location": *"kitchen"' "$work/answer.json" || { echo "main_job: the answer is not about the kitchen" >&2; exit 1; }
grep -q '"target": *"food"' "$work/answer.json" || { echo "main_job: the answer is not about food" >&2; exit 1; }
grep -q "^locations  42 " "$work/summary.txt" || { echo "main_job: expected 42 locations" >&2; exit 1; }
grep -q "people (19 with an office)" "$work/summary.txt" || { echo "main_job: expected 19 people with an office" >&2; exit 1; }
# Bad usage exits 2, a missing world 1.
set +e
"$info" --no-such-option >/dev/null 2>&1; [[ $? == 2 ]] || { echo "main_job: bad usage should exit 2" >&2; exit 1; }
"$info" --world "$work/none.yaml" >/dev/null 2>&1; [[ $? == 1 ]] || { echo "main_job: missing world should exit 1" >&2; exit 1; }
"$make_building" --out "$work/x" --scale 0 >/dev/null 2>&1; [[ $? == 1 ]] || { echo "main_job: --scale 0 should exit 1" >&2; exit 1; }
set -e
rm -rf "$work"
echo "main_job: ok"

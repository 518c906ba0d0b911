#!/usr/bin/env bash
# The README's main job on the example building, as cmake/scripts/example.sh runs it:
# main_job.sh <qaview-make-building> <qaview-info> <work dir>
set -euo pipefail
make_building=$1 info=$2 work=$3
rm -rf "$work"
"$make_building" --out "$work/building" --seed 1
for f in floor.yaml floor.pgm floor.geojson knowledge.sqlite world.yaml truth.bt truth.json; do
  [[ -s "$work/building/$f" ]] || { echo "main_job: $f missing or empty" >&2; exit 1; }
done
"$info" --world "$work/building/world.yaml" --png "$work/world.png" --prior "$work/prior.bt" >"$work/summary.txt"
cat "$work/summary.txt"
[[ -s "$work/world.png" && -s "$work/prior.bt" ]] || { echo "main_job: world.png or prior.bt missing" >&2; exit 1; }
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

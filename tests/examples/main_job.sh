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
for f in world.png prior.bt topomap.yaml topomap.png answer.json answer.png answer-image.png trace.json run.png; do
  [[ -s "$work/$f" ]] || { echo "main_job: $f missing or empty" >&2; exit 1; }
done
grep -q '"location": *"kitchen"' "$work/answer.json" || { echo "main_job: the answer is not about the kitchen" >&2; exit 1; }
grep -q '"target": *"food"' "$work/answer.json" || { echo "main_job: the answer is not about food" >&2; exit 1; }
grep -q '"status": *"answered"' "$work/trace.json" || { echo "main_job: the simulated robot did not answer" >&2; exit 1; }
[[ "$(head -c 8 "$work/answer-image.png" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] ||
  { echo "main_job: the answer image is not a PNG" >&2; exit 1; }
grep -q '"width": *640' "$work/trace.json" || { echo "main_job: the answer image is not the camera's 640 px" >&2; exit 1; }
grep -q "^locations  42 " "$work/summary.txt" || { echo "main_job: expected 42 locations" >&2; exit 1; }
grep -q "people (19 with an office)" "$work/summary.txt" || { echo "main_job: expected 19 people with an office" >&2; exit 1; }
# Bad usage exits 2, a missing world 1.
set +e
"$info" --no-such-option >/dev/null 2>&1; [[ $? == 2 ]] || { echo "main_job: bad usage should exit 2" >&2; exit 1; }
"$info" --world "$work/none.yaml" >/dev/null 2>&1; [[ $? == 1 ]] || { echo "main_job: missing world should exit 1" >&2; exit 1; }
"$make_building" --out "$work/x" --scale 0 >/dev/null 2>&1; [[ $? == 1 ]] || { echo "main_job: --scale 0 should exit 1" >&2; exit 1; }
ask="$build/tools/qaview-ask"
"$ask" --world "$work/building/world.yaml" "Please open the door." --image "$work/no.png" >/dev/null 2>&1
[[ $? == 3 ]] || { echo "main_job: a request that is not a question should exit 3" >&2; exit 1; }
"$ask" --world "$work/building/world.yaml" --start 0,0,0 "Is there food in the kitchen?" --image "$work/no.png" >/dev/null 2>&1
[[ $? == 1 ]] || { echo "main_job: a start inside a wall should exit 1" >&2; exit 1; }
[[ ! -e "$work/no.png" ]] || { echo "main_job: a failed qaview-ask wrote its image" >&2; exit 1; }
# An asker's "my office" is theirs: the question is parsed once, with the asker, and the loop
# drives for (cse101, empty) (answered, or the short time budget ran out: not "not a question").
"$ask" --world "$work/building/world.yaml" --asker "Michael Chung" "Is my office empty?" --max-time 20 \
  --image "$work/office.png" --trace "$work/office.json" >/dev/null 2>&1
rc=$?
[[ $rc == 0 || $rc == 4 ]] || { echo "main_job: an asker's 'my office' question exited $rc" >&2; exit 1; }
grep -q '"location": *"cse101"' "$work/office.json" || { echo "main_job: 'my office' is not the asker's cse101" >&2; exit 1; }
grep -q '"asker": *"Michael Chung"' "$work/office.json" || { echo "main_job: the trace lost the asker" >&2; exit 1; }
# The printer room's door is closed in this truth: the robot cannot see in (exit 4, the trace says why).
"$ask" --world "$work/building/world.yaml" "Is there a stapler in the printer room?" --image "$work/no.png" \
  --trace "$work/closed.json" >/dev/null 2>&1
[[ $? == 4 ]] || { echo "main_job: a question the robot cannot answer should exit 4" >&2; exit 1; }
[[ ! -e "$work/no.png" ]] || { echo "main_job: an unanswered question wrote an image" >&2; exit 1; }
grep -q '"status": *"unreachable"' "$work/closed.json" || { echo "main_job: expected status unreachable" >&2; exit 1; }
set -e
rm -rf "$work"
echo "main_job: ok"

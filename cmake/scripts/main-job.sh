#!/usr/bin/env bash
# The main job on the bundled example building, with already-built tools:
#   main-job.sh <build-dir> <output-dir> ["QUESTION"]
# Generates the example floor, summarises it (with its 3D prior and a picture), samples its
# topological map, scores every viewpoint for the question (v* on the prior and a picture), and
# answers it in simulation: the robot drives from the reception in the floor's ground truth,
# refines v* from what it sees, and returns the camera image (answer-image.png) with the run's
# trace (trace.json) and the paper's Fig. 4 for the run (run.png).
set -euo pipefail
build=$1 out=$2
question=${3:-Is there food in the kitchen?}
mkdir -p "$out"
"$build/examples/qaview-make-building" --out "$out/building" --seed 1
"$build/tools/qaview-info" --world "$out/building/world.yaml" --png "$out/world.png" --prior "$out/prior.bt" --seed 1 \
  >"$out/summary.txt"
cat "$out/summary.txt"
"$build/tools/qaview-topomap" --map "$out/building/floor.yaml" --seed 1 --out "$out/topomap.yaml" \
  --png "$out/topomap.png" --stats
"$build/tools/qaview-parse" --world "$out/building/world.yaml" "$question"
"$build/tools/qaview-score" --world "$out/building/world.yaml" --topomap "$out/topomap.yaml" --question "$question" \
  --top 3 --json "$out/answer.json" --png "$out/answer.png"
"$build/tools/qaview-ask" --world "$out/building/world.yaml" --seed 1 "$question" --image "$out/answer-image.png" \
  --trace "$out/trace.json" --png "$out/run.png"
echo "main job: outputs in $out (summary.txt, world.png, prior.bt, topomap.yaml/png, answer.json/png," \
  "answer-image.png, trace.json, run.png)" >&2

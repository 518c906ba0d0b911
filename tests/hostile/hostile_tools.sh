#!/usr/bin/env bash
# The hostile-input suite (issue 15): every tool and file format given the extremes of its numeric
# fields, non-regular files, outputs equal to inputs or to each other, spoilt files. Each case
# asserts the exit code, the field named in the message, and that nothing in the scratch folder
# was created, removed or changed (see hostile_lib.sh).
# Usage: hostile_tools.sh <folder of the qaview-* tools> <scratch folder, recreated>
source "$(dirname "${BASH_SOURCE[0]}")/hostile_lib.sh"
BIN=$(cd "$1" && pwd)
ROOT=$2
rm -rf "$ROOT" && mkdir -p "$ROOT/w" "$ROOT/log"
W=$ROOT/w
LOG=$ROOT/log
tiny_world "$W"
cd "$W" || exit 1
echo "a user's file" >out.yaml.partial       # never deleted by a failed run
mkdir existing_dir existing.json && mkfifo fifo.json fifo.yaml && ln -s world.yaml link.png
printf 'id: t\nplaces:\n  - {id: 1, x: 0.1, y: 0.1, views: [{id: 1, x: 0.1, y: 0.1, theta: 0}]}\n' >t.yaml
printf 'type: polygon\ncoordinates: [[0, 0], [0.2, 0], [0.2, 0.2]]\n' >r.yaml

echo "== one output policy: outputs that are inputs, non-regular or doubled outputs, folders, extensions"
expect 1 "people.csv: is also an input" "$BIN/qaview-kb" import --people people.csv --locations locations.csv \
  --targets targets.csv --out people.csv
expect 1 "tiny.yaml: is also an input" "$BIN/qaview-topomap" --map tiny.yaml --out tiny.yaml
expect 1 "extension must be .png" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --png tiny.pgm
expect 1 "world.yaml.*is also an input|link.png: is also an input" "$BIN/qaview-info" --world world.yaml --png link.png
expect 1 "existing.json: exists and is a directory" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --json existing.json
expect 1 "existing_dir: extension must be .json" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --json existing_dir
expect 1 "same file as the output" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --json a.json --geojson ./a.json
expect 1 "fifo.json: exists and is a FIFO" "$BIN/qaview-score" --world world.yaml --location room --json fifo.json
ln -s /dev/null null.bt
expect 1 "null.bt: exists and is a device \(through a symbolic link\)" "$BIN/qaview-prior" --world world.yaml --out null.bt
rm null.bt
expect 1 "the folder 'missing_dir' does not exist" "$BIN/qaview-score" --world world.yaml --location room \
  --json a.json --png missing_dir/a.png
expect 1 "a.txt: extension must be .bt or .ot" "$BIN/qaview-info" --world world.yaml --png a.png --prior a.txt
ln -s kb.sqlite kb.bt
expect 1 "kb.bt: is also an input" "$BIN/qaview-prior" --world world.yaml --out kb.bt
rm kb.bt

echo "== a NUL in a CSV field is shown, not cut"
printf 'name,aliases,office\nAnn\0a,,room\n' >nul.csv
expect 1 "nul.csv: line 2, column 1: name: 'Ann\\\\x00a' contains a control character" "$BIN/qaview-kb" import \
  --people nul.csv --locations locations.csv --targets targets.csv --out nul.sqlite
rm nul.csv

echo "== ranges of the map YAML"
for bad in 0 -0.05 1e-300 1e300 .nan; do
  map_yaml bad.yaml "$bad" "[0.0, 0.0, 0.0]" 0
  expect 1 "bad.yaml: key 'resolution': must be (in \[0.001, 10\]|finite)" "$BIN/qaview-topomap" --map bad.yaml --out out.yaml
done
for bad in "[1e15, 1e15, 0.0]" "[1e308, 0.0, 0.0]" "[-2e6, 0.0, 0.0]"; do
  map_yaml bad.yaml 0.05 "$bad" 0
  expect 1 "bad.yaml: key 'origin'" "$BIN/qaview-topomap" --map bad.yaml --out out.yaml
done
for bad in 2 -1 0.5 yes_please; do
  map_yaml bad.yaml 0.05 "[0.0, 0.0, 0.0]" "$bad"
  expect 1 "bad.yaml: key 'negate': must be 0, 1, true or false" "$BIN/qaview-topomap" --map bad.yaml --out out.yaml
done
map_yaml bad.yaml 0.05 "[0.0, 0.0, 0.0]" 0 "resolution: 0.1
"
expect 1 "bad.yaml: key 'resolution': given twice" "$BIN/qaview-topomap" --map bad.yaml --out out.yaml
rm bad.yaml

echo "== a world whose map lies outside the octree, or whose heights are millimetres"
mkdir far && cp tiny.pgm tiny.geojson kb.sqlite world.yaml far/
map_yaml far/tiny.yaml 0.05 "[2000.0, 2000.0, 0.0]" 0
printf '{"type": "FeatureCollection", "frame": "map", "features": []}\n' >far/tiny.geojson
expect 1 "far/tiny.yaml: key 'origin': the map spans .* outside the ±1638.4 m" "$BIN/qaview-prior" \
  --world far/world.yaml --out far.bt
cp tiny.yaml far/tiny.yaml
for h in 750 1e6 1e300; do
  desk_geojson far/tiny.geojson "$h"
  expect 1 "tiny.geojson: .*height_m: .*(is above the prior's max_height_m of 20 m \(millimetres\?\)|<= 1e\+06)" \
    "$BIN/qaview-info" --world far/world.yaml
done
cp tiny.geojson far/tiny.geojson
for bad in "rays_h: 100000" "rays_v: 0" "yaws: 1000000" "yaws: -1" "max_range_m: 1e300" "height_m: 1e300"; do
  printf 'map: tiny.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\ncamera:\n  %s\n' "$bad" >far/world.yaml
  expect 1 "world.yaml: key 'camera.${bad%%:*}'" "$BIN/qaview-info" --world far/world.yaml
done
printf 'map: tiny.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\nrobot:\n  radius_m: 1e300\n' >far/world.yaml
expect 1 "key 'robot.radius_m'" "$BIN/qaview-score" --world far/world.yaml --location room
rm -r far

echo "== options out of range"
expect 2 "seed" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --seed -1
expect 2 "seed" "$BIN/qaview-prior" --world world.yaml --out a.bt --seed -1
expect 2 "seed" "$BIN/qaview-info" --world world.yaml --seed 18446744073709551616
expect 2 "--burn-in: must be in \[0, sweeps\)" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --sweeps 3
expect 2 "--views: must be in \[1, 360\]" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --views 100000000
expect 2 "--sweeps: must be in \[1, 1000000\]" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --sweeps 0
expect 2 "sweeps" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --sweeps 2147483648
expect 2 "--id: must be UTF-8" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --id $'caf\xe9'
expect 1 "--png-scale: must be in \[1, 64\]" "$BIN/qaview-info" --world world.yaml --png a.png --png-scale 100000
expect 1 "--png-scale: must be in \[1, 64\]" "$BIN/qaview-topomap" --map tiny.yaml --out out.yaml --png a.png \
  --png-scale 0

echo "== the Gibbs parameter file"
# A free 2 m square (40 × 40 cells of 0.05 m): room for places, so that radii are checked against the cells.
{ printf 'P5\n40 40\n255\n'; head -c 1600 /dev/zero | tr '\0' '\376'; } >room.pgm
printf 'image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' >room.yaml
for r in 0.01 0.04; do
  printf 'neighbourhood_radius: %s\n' "$r" >p.yaml
  expect 1 "GibbsOptions::neighbourhood_radius_m: $r m is .* cells of the map; it must be 1 to 200 cells" \
    "$BIN/qaview-topomap" --map room.yaml --params p.yaml --out out.yaml
done
for kv in "neighbourhood_radius: 500" "neighbourhood_radius: 1e6" \
  "empty_potential: 1e308" "empty_potential: 0" "sweeps: 2147483648" \
  "sweeps: -1" "min_spur_length: 1e300" "min_obstacle_dist: .nan"; do
  printf '%s\n' "$kv" >p.yaml
  expect 1 "p.yaml: key '${kv%%:*}'" "$BIN/qaview-topomap" --map tiny.yaml --params p.yaml --out out.yaml
done
printf 'sweeps: 10\nsweeps: 20\n' >p.yaml
expect 1 "p.yaml: key 'sweeps': given twice" "$BIN/qaview-topomap" --map tiny.yaml --params p.yaml --out out.yaml
rm p.yaml

echo "== readers agree: JSON topomaps, region YAML, FIFOs, knowledge bases"
json_topo() {
  printf '{"id": "t", %s "places": [{"id": %s, "x": 0.1, "y": 0.1, "views": [{"id": 1, "x": 0.1, "y": 0.1, "theta": 0}]}%s]}\n' \
    "$1" "$2" "$3" >t.json
}
json_topo '"frame": "map",' 1 ', {"id": 1, "x": 0.2, "y": 0.2}'
expect 1 "t.json: places\[1\].id: duplicate place id 1" "$BIN/qaview-score" --world world.yaml --location room --topomap t.json
json_topo '"frame": "map",' 2147483648 ''
expect 1 "t.json: places\[0\].id: must be in" "$BIN/qaview-score" --world world.yaml --location room --topomap t.json
json_topo '' 1 ''
expect 1 "t.json: frame: must be \"map\"" "$BIN/qaview-score" --world world.yaml --location room --topomap t.json
json_topo '"frame": "odom",' 1 ''
expect 1 "t.json: frame: must be \"map\"" "$BIN/qaview-score" --world world.yaml --location room --topomap t.json
rm t.json
printf 'id: t\nplaces:\n  - {id: 1, x: 0.1, y: 0.1}\n  - {id: 2, x: 0.2, y: 0.1}\nedges:\n  - {a: 1, b: 2, length: -1}\n' >e.yaml
expect 1 "e.yaml: edges\[0\].length: length must be >= 0" "$BIN/qaview-score" --world world.yaml --location room --topomap e.yaml
printf 'id: t\nplaces:\n  - {id: 1, x: 0.1, y: 0.1}\nedges:\n  - {a: 1, b: 1}\n' >e.yaml
expect 1 "e.yaml: edges\[0\]: joins place 1 to itself" "$BIN/qaview-score" --world world.yaml --location room --topomap e.yaml
rm e.yaml
expect 1 "fifo.json: not a regular file" "$BIN/qaview-score" --world world.yaml --location room --topomap fifo.json
expect 1 "fifo.json: not a regular file" "$BIN/qaview-parse" --csv . --eval fifo.json
expect 1 "fifo.yaml: not a regular file" "$BIN/qaview-topomap" --map fifo.yaml --out out.yaml
expect 1 "existing_dir: not a regular file" "$BIN/qaview-topomap" --map existing_dir --out out.yaml
printf 'type: polygon\ncoordinates: [[0, 0], [1, 0], [1, 1]]\ncoordinates: [[0, 0], [2, 0], [2, 2]]\n' >dup.yaml
expect 1 "dup.yaml: key 'coordinates': given twice" "$BIN/qaview-score" --world world.yaml --region dup.yaml
rm dup.yaml
if command -v sqlite3 >/dev/null; then
  cp kb.sqlite bad.sqlite
  sqlite3 bad.sqlite "UPDATE qaview_meta SET value = '2' WHERE key = 'schema_version'"
  expect 1 "bad.sqlite: qaview_meta.schema_version: is '2'" "$BIN/qaview-kb" list bad.sqlite
  cp kb.sqlite bad.sqlite
  sqlite3 bad.sqlite "UPDATE location_names SET position = 0.5"
  expect 1 "bad.sqlite: table location_names: column 'position' must hold an integer" "$BIN/qaview-kb" list bad.sqlite
  rm bad.sqlite
else
  echo "skip: sqlite3 is not installed (knowledge-base schema cases)"
fi

echo "== IMDF archives (issue 27): deep nesting, huge strings, duplicate ids, rings without area, anchors"
# imdf_unit <file> <name> <ring>: a unit.geojson of one unit on level L1.
imdf_unit() {
  printf '{"type": "FeatureCollection", "features": [{"type": "Feature", "id": "u1", "feature_type": "unit", "properties": {"category": "room", "level_id": "L1", "name": {"en": "%s"}}, "geometry": {"type": "Polygon", "coordinates": [%s]}}]}\n' "$2" "$3" >"$1"
}
BOX='[[-122.30000, 47.60000], [-122.29990, 47.60000], [-122.29990, 47.60006], [-122.30000, 47.60006], [-122.30000, 47.60000]]'
mkdir imdf
printf '{"type": "FeatureCollection", "features": [{"type": "Feature", "id": "L1", "feature_type": "level", "properties": {}, "geometry": null}]}\n' >imdf/level.geojson
imdf_unit imdf/unit.geojson "Room" "$BOX"
printf 'origin:\n  wgs84: [-122.3, 47.6]\n  map: [0, 0]\nrotation_deg: 0\n' >anchor.yaml
IMDF=("$BIN/qaview-import-imdf" --imdf imdf --level L1 --anchor anchor.yaml --out floor.geojson)
"${IMDF[@]}" >/dev/null || echo "FAIL: the IMDF fixture does not import"
rm -f floor.geojson
cp imdf/unit.geojson unit.saved
# Valid JSON nested 100 000 levels deep (a recursive copy of it overflows the stack).
deep_json() { printf '%s' "$1"; head -c 100000 /dev/zero | tr '\0' '['; head -c 100000 /dev/zero | tr '\0' ']'; printf '}\n'; }
deep_json '{"type": "FeatureCollection", "features": ' >imdf/unit.geojson
expect 1 "unit.geojson: nesting: arrays and objects nested deeper than 64 levels" "${IMDF[@]}"
imdf_unit imdf/unit.geojson "$(head -c 2000000 /dev/zero | tr '\0' 'x')" "$BOX"
expect 1 "unit.geojson: string: a string of 2000000 bytes, more than the limit" "${IMDF[@]}"
imdf_unit imdf/unit.geojson "$(head -c 5000 /dev/zero | tr '\0' 'x')" "$BOX"
expect 1 "unit.geojson: features\[0\] \(id 'u1'\): properties.name.en: longer than 1024 bytes" "${IMDF[@]}"
imdf_unit imdf/unit.geojson "Room" '[[-122.3, 47.6], [-122.2999, 47.6], [-122.2998, 47.6], [-122.3, 47.6]]'
expect 1 "unit.geojson: features\[0\] \(id 'u1'\): geometry.coordinates\[0\]: the ring has no area" "${IMDF[@]}"
printf '{"type": "FeatureCollection", "features": [{"type": "Feature", "id": "L1", "feature_type": "unit", "properties": {"level_id": "L1"}, "geometry": {"type": "Polygon", "coordinates": [%s]}}]}\n' "$BOX" >imdf/unit.geojson
expect 1 "unit.geojson: features\[0\] \(id 'L1'\): id: duplicate feature id" "${IMDF[@]}"
printf '{"type": "FeatureCollection", "features": [{"type": "Feature", "id": "u1", "feature_type": "unit", "properties": {"level_id": "L1"}, "geometry": {"type": "Polygon", "coordinates": [%s]}}, {"type": "Feature", "id": "u1", "feature_type": "unit", "properties": {"level_id": "L1"}, "geometry": {"type": "Polygon", "coordinates": [%s]}}]}\n' "$BOX" "$BOX" >imdf/unit.geojson
expect 1 "unit.geojson: features\[1\] \(id 'u1'\): id: duplicate feature id" "${IMDF[@]}"
cp unit.saved imdf/unit.geojson
printf 'origin:\n  wgs84: [-122.3, 47.6]\nrotation_deg: 1e308\n' >bad-anchor.yaml
expect 1 "bad-anchor.yaml: rotation_deg: must be in \[-360, 360\]" "$BIN/qaview-import-imdf" --imdf imdf --level L1 \
  --anchor bad-anchor.yaml --out floor.geojson
printf 'pairs:\n  - {map: [0, 0], wgs84: [-122.3, 47.6]}\n  - {map: [0.00001, 0], wgs84: [-122.2999, 47.6]}\n' >bad-anchor.yaml
expect 1 "bad-anchor.yaml: pairs: the fitted scale .* is not in \[0.5, 2" "$BIN/qaview-import-imdf" --imdf imdf \
  --level L1 --anchor bad-anchor.yaml --out floor.geojson
rm bad-anchor.yaml
# Other JSON readers bound the nesting too: a topological map, a semantic map.
deep_json '{"id": "t", "places": ' >deep.json
expect 1 "deep.json: nesting" "$BIN/qaview-score" --world world.yaml --location room --topomap deep.json
mkdir deep && cp tiny.pgm tiny.yaml kb.sqlite deep/
printf 'map: tiny.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\n' >deep/world.yaml
deep_json '{"type": "FeatureCollection", "frame": "map", "features": ' >deep/tiny.geojson
expect 1 "tiny.geojson: nesting" "$BIN/qaview-info" --world deep/world.yaml
rm -r deep deep.json

echo "== --kb-out makes its folder; temporaries of a killed run are swept by the next (issue 27)"
CASES=$((CASES + 1))
if "${IMDF[@]}" --kb-out kb/new >/dev/null 2>"$LOG/err" && [[ -f kb/new/locations.csv && -f floor.geojson ]]; then
  echo "ok   case $CASES: --kb-out kb/new made the folder"
else
  echo "FAIL case $CASES: --kb-out kb/new:"; sed 's/^/    /' "$LOG/err" | head -3; FAILURES=$((FAILURES + 1))
fi
rm -rf kb floor.geojson
CASES=$((CASES + 1))
imdf_unit imdf/unit.geojson "$(head -c 1000 /dev/zero | tr '\0' 'x')" "$BOX"
{ (ulimit -f 1; exec "${IMDF[@]}") >/dev/null 2>&1; } 2>/dev/null
left=$(find . -maxdepth 1 -name '.floor.geojson.*.tmp.geojson' | wc -l)
"${IMDF[@]}" >/dev/null 2>&1
after=$(find . -maxdepth 1 -name '.floor.geojson.*.tmp.geojson' | wc -l)
if [[ $left -ge 1 && $after == 0 && -f floor.geojson ]]; then
  echo "ok   case $CASES: the temporary a SIGXFSZ left was swept by the next run"
else
  echo "FAIL case $CASES: temporaries after the killed run: $left, after the next run: $after"
  FAILURES=$((FAILURES + 1))
fi
find . -maxdepth 1 -name '.floor.geojson.*.tmp.geojson' -delete
rm -f floor.geojson
cp unit.saved imdf/unit.geojson && rm unit.saved

echo "== a pose inside a wall renders, with a warning (issue 27)"
CASES=$((CASES + 1))
"$BIN/qaview-prior" --world world.yaml --out truth.bt >/dev/null
# tiny.pgm's occupied cell in row 2 (from the top), column 3: x 0.175, y 0.125 m.
if "$BIN/qaview-render" --world world.yaml --truth truth.bt --pose 0.175,0.125,0 --image wall.png >/dev/null \
  2>"$LOG/err" && grep -q "warning: the pose (0.175, 0.125) is in an occupied cell" "$LOG/err" && [[ -f wall.png ]] &&
  "$BIN/qaview-render" --world world.yaml --truth truth.bt --pose 0.025,0.025,0 --image free.png >/dev/null \
    2>"$LOG/err2" && ! grep -q warning "$LOG/err2"; then
  echo "ok   case $CASES: qaview-render warns of a pose in an occupied cell, not of a free one"
else
  echo "FAIL case $CASES: qaview-render in a wall:"; sed 's/^/    /' "$LOG/err" | head -3; FAILURES=$((FAILURES + 1))
fi
rm -f truth.bt wall.png free.png

echo "== a camera whose rays × range is too much work (issue 27)"
mkdir cam && cp tiny.pgm tiny.yaml tiny.geojson kb.sqlite cam/
printf 'map: tiny.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\ncamera:\n  rays_h: 1000\n  rays_v: 1000\n  max_range_m: 1000\n' >cam/world.yaml
expect 1 "world.yaml: key 'camera.max_range_m': rays_h × rays_v × max_range_m must be at most" "$BIN/qaview-ask" \
  --world cam/world.yaml --image a.png "Is Anna in the room?"
rm -r cam

echo "== spoilt OctoMaps: extreme res, truncated, bit-flipped"
for res in 1e-300 5e-324 1e300 0 -1 nan; do
  printf '# Octomap OcTree binary file\nid OcTree\nsize 0\nres %s\ndata\n' "$res" >m.bt
  expect 1 "m.bt: .*res must be in \[0.001, 10\] m" "$BIN/qaview-score" --octomap m.bt --region r.yaml --topomap t.yaml
done
"$BIN/qaview-prior" --world world.yaml --out good.bt >/dev/null
size=$(stat -c %s good.bt)
head -c $((size - 7)) good.bt >m.bt
expect 1 "m.bt" "$BIN/qaview-score" --octomap m.bt --region r.yaml --topomap t.yaml
cp good.bt m.bt
printf '\xff\xff' | dd of=m.bt bs=1 seek=$((size - 3)) conv=notrunc status=none
expect 1 "m.bt" "$BIN/qaview-score" --octomap m.bt --region r.yaml --topomap t.yaml
# 7 pruned 512³ occupied blocks: ~9.4·10^8 voxels from 68 bytes, refused by the default limit.
{
  printf '# Octomap OcTree binary file\nid OcTree\nsize 14\nres 0.05\ndata\n'
  for _ in 1 2 3 4 5 6; do printf '\x03\x00'; done # six inner nodes down the first child
  printf '\xaa\x2a'                                 # then seven occupied leaves of 512^3 voxels
} >m.bt
expect 1 "m.bt: data: describes 939524096 occupied voxels, more than the limit 100000000" \
  "$BIN/qaview-score" --octomap m.bt --region r.yaml --topomap t.yaml
rm m.bt good.bt
truncate -s 0 empty.yaml
expect 1 "empty.yaml" "$BIN/qaview-topomap" --map empty.yaml --out out.yaml
rm empty.yaml
finish

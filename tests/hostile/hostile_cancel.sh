#!/usr/bin/env bash
# Ctrl-C stops any long tool within one second and leaves no output (issues 15 and 27): each case starts a
# tool on a map big enough to keep it busy, sends SIGINT (or SIGTERM) to its PID a delay after the
# tool is ready for it (so that the signal lands in a given stage), and checks the exit code,
# "cancelled" on stderr, the time from the signal to the exit, and that the scratch folder did
# not change.
# Usage: hostile_cancel.sh <folder of the qaview-* tools> <scratch folder, recreated> [<real data folder>]
source "$(dirname "${BASH_SOURCE[0]}")/hostile_lib.sh"
BIN=$(cd "$1" && pwd)
ROOT=$2
DATA=${3:-}
[[ -n "$DATA" && -d "$DATA" ]] && DATA=$(cd "$DATA" && pwd)
rm -rf "$ROOT" && mkdir -p "$ROOT/w" "$ROOT/log"
W=$ROOT/w
LOG=$ROOT/log
tiny_world "$W"
cd "$W" || exit 1
# A 2000 × 2000 free floor of 0.05 m cells (100 m square): seconds of distance fields and sampling.
{ printf 'P5\n2000 2000\n255\n'; head -c 4000000 /dev/zero | tr '\0' '\376'; } >big.pgm
printf 'image: big.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' >big.yaml
printf 'map: big.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\n' >big-world.yaml

# interrupt <signal> <delay s> <command>...: starts it, signals its PID after the delay, asserts.
interrupt() {
  local sig=$1 delay=$2
  shift 2
  CASES=$((CASES + 1))
  local before after rc t0 t1 ms
  before=$(snapshot)
  "$@" >"$LOG/out" 2>"$LOG/err" </dev/null &
  local pid=$!
  # The delay counts from when the tool catches SIGINT (tools::run installs the handlers as main
  # starts): before that a background command ignores SIGINT, and loading the shared libraries
  # alone takes a few tenths of a second (more under the sanitizers). At most 10 s.
  local caught
  for _ in $(seq 500); do
    caught=$(awk '/^SigCgt:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
    [[ -n "$caught" ]] && (( (16#$caught >> 1) & 1 )) && break
    sleep 0.02
  done
  sleep "$delay"
  if ! kill -0 "$pid" 2>/dev/null; then
    echo "FAIL case $CASES: $*: ended before the signal (after ${delay} s): the case does not test cancelling"
    sed 's/^/    /' "$LOG/err" | tail -3
    FAILURES=$((FAILURES + 1)); return
  fi
  t0=$(date +%s%N)
  kill -s "$sig" "$pid"
  # Bounded wait: 10 s, then SIGKILL (a tool that ignores the signal fails the case).
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then kill -s KILL "$pid"; fi
  wait "$pid"
  rc=$?
  t1=$(date +%s%N)
  ms=$(((t1 - t0) / 1000000))
  after=$(snapshot)
  local what="case $CASES: SIG$sig after ${delay} s: $*"
  if [[ $rc != 1 ]] || ! grep -q "cancelled" "$LOG/err"; then
    echo "FAIL $what: exit code $rc, stderr:"; sed 's/^/    /' "$LOG/err" | tail -3
    FAILURES=$((FAILURES + 1)); return
  fi
  if ((ms > 1000)); then
    echo "FAIL $what: took $ms ms after the signal (limit 1000 ms)"; FAILURES=$((FAILURES + 1)); return
  fi
  if [[ "$before" != "$after" ]]; then
    echo "FAIL $what: the scratch folder changed:"; diff <(echo "$before") <(echo "$after") | head -10 | sed 's/^/    /'
    FAILURES=$((FAILURES + 1)); return
  fi
  echo "ok   $what: stopped in $ms ms"
}

TOPO=("$BIN/qaview-topomap" --map big.yaml --sweeps 1000000 --out out.yaml --json out.json --png out.png)
interrupt INT 0.3 "${TOPO[@]}"   # distance fields
interrupt INT 4 "${TOPO[@]}"     # sampling
interrupt TERM 4 "${TOPO[@]}"
# qaview-score builds the prior and the topological map of a world without one (interrupted there).
interrupt INT 0.5 "$BIN/qaview-score" --world big-world.yaml --location room --json out.json
# qaview-render (issue 27): a signal before the render ends writes no image. Its truth has walls
# every 10 m over the 100 m floor (about 1.6 M voxels), so loading and preparing it takes half a
# second: on the free floor the whole render ended in 0.05 s on a quiet machine, before any
# signal. (With walls every metre, 16 M voxels, it stopped 2.8 s after the signal: loading a
# truth is not interruptible.)
python3 - <<'PY'
import sys
n = 2000
with open("walls.pgm", "wb") as f:
    f.write(b"P5\n%d %d\n255\n" % (n, n))
    wall, room = bytes([0]) * n, bytes((0 if x % 200 == 0 else 254) for x in range(n))
    for y in range(n):
        f.write(wall if y % 200 == 0 else room)
PY
sed 's/big.pgm/walls.pgm/' big.yaml >walls.yaml
printf 'map: walls.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\n' >walls-world.yaml
"$BIN/qaview-prior" --world walls-world.yaml --out truth.bt >/dev/null
RENDER=("$BIN/qaview-render" --world walls-world.yaml --truth truth.bt --pose 52.5,52.5,0 --image out.png --depth depth.png)
interrupt INT 0.1 "${RENDER[@]}"  # loading the truth
# qaview-import-imdf on a large archive (issue 27): 60 000 units, 20 MB (seconds of parsing,
# converting, validating and formatting).
mkdir imdf
printf '{"type": "FeatureCollection", "features": [{"type": "Feature", "id": "L1", "feature_type": "level", "properties": {}, "geometry": null}]}\n' >imdf/level.geojson
awk -v N=60000 'BEGIN { printf "{\"type\": \"FeatureCollection\", \"features\": [";
  for (i = 0; i < N; i++) { x = -122.3 + (i % 250) * 0.00005; y = 47.6 + int(i / 250) * 0.00005;
    printf "%s{\"type\": \"Feature\", \"id\": \"u%d\", \"feature_type\": \"unit\", \"properties\": {\"category\": \"room\", \"level_id\": \"L1\", \"name\": {\"en\": \"Room %d\"}}, \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[[%.6f, %.6f], [%.6f, %.6f], [%.6f, %.6f], [%.6f, %.6f], [%.6f, %.6f]]]}}",
      (i ? ", " : ""), i, i, x, y, x + 0.00004, y, x + 0.00004, y + 0.00004, x, y + 0.00004, x, y }
  printf "]}\n" }' >imdf/unit.geojson
printf 'origin:\n  wgs84: [-122.3, 47.6]\n  map: [0, 0]\nrotation_deg: 0\n' >anchor.yaml
IMPORT=("$BIN/qaview-import-imdf" --imdf imdf --level L1 --anchor anchor.yaml --out floor.geojson --kb-out kb)
interrupt INT 0.3 "${IMPORT[@]}"  # parsing
interrupt INT 1.2 "${IMPORT[@]}"  # converting and validating
if [[ -n "$DATA" && -f "$DATA/uw-cse/real-floor4.yaml" ]]; then
  interrupt INT 3 "$BIN/qaview-topomap" --map "$DATA/uw-cse/real-floor4.yaml" --sweeps 1000000 --out out.yaml
else
  echo "skip: the real maps (../shared/data/uw-cse) are absent: the real-floor4 case does not run"
fi
finish

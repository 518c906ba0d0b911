# Helpers of the hostile-input suite (sourced by hostile_*.sh). Every case runs one tool on a bad
# input and asserts: the exit code, the field (or option) named on stderr, that no file of the
# scratch folder was created, removed or changed (no output, no temporary, no input touched),
# and that it ended within its time limit.
set -u
FAILURES=0
CASES=0

# snapshot: every entry of $W with its type, and the checksum of every regular file.
snapshot() {
  (cd "$W" && find . -printf '%y %p\n' | LC_ALL=C sort && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum)
}

# expect <exit code> <regex on stderr> <command>...: one hostile case.
expect() {
  local want=$1 pattern=$2
  shift 2
  CASES=$((CASES + 1))
  local before after rc
  before=$(snapshot)
  timeout 120 "$@" >"$LOG/out" 2>"$LOG/err" </dev/null
  rc=$?
  after=$(snapshot)
  local what="case $CASES: $*"
  if [[ $rc != "$want" ]]; then
    echo "FAIL $what: exit code $rc, expected $want"; sed 's/^/    /' "$LOG/err" | head -5
    FAILURES=$((FAILURES + 1)); return
  fi
  if ! grep -qE -- "$pattern" "$LOG/err"; then
    echo "FAIL $what: stderr does not match '$pattern':"; sed 's/^/    /' "$LOG/err" | head -5
    FAILURES=$((FAILURES + 1)); return
  fi
  if [[ "$before" != "$after" ]]; then
    echo "FAIL $what: the scratch folder changed:"; diff <(echo "$before") <(echo "$after") | head -10 | sed 's/^/    /'
    FAILURES=$((FAILURES + 1)); return
  fi
  echo "ok   $what"
}

finish() {
  echo "$CASES cases, $FAILURES failed"
  [[ $FAILURES == 0 ]]
}

# tiny_world <folder>: a 5 × 5 map of 0.05 m cells, a semantic map with a desk, and a knowledge
# base made by qaview-kb (the files the hostile cases spoil one field at a time).
tiny_world() {
  local d=$1
  mkdir -p "$d"
  printf 'P2\n5 5\n255\n254 254 254 254 254\n254 254 254 254 254\n254 254 254 0 254\n254 0 254 254 254\n254 254 254 254 254\n' >"$d/tiny.pgm"
  map_yaml "$d/tiny.yaml" 0.05 "[0.0, 0.0, 0.0]" 0
  desk_geojson "$d/tiny.geojson" 0.75
  printf 'symbol,category,names\nroom,office,room\n' >"$d/locations.csv"
  printf 'symbol,kind,names\nperson,person,person\nfood,object,food\n' >"$d/targets.csv"
  printf 'name,aliases,office\nAnna,,room\n' >"$d/people.csv"
  "$BIN/qaview-kb" import --people "$d/people.csv" --locations "$d/locations.csv" --targets "$d/targets.csv" \
    --out "$d/kb.sqlite" >/dev/null
  printf 'map: tiny.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\n' >"$d/world.yaml"
}

# map_yaml <file> <resolution> <origin> <negate> [extra lines]
map_yaml() {
  printf 'image: tiny.pgm\nresolution: %s\norigin: %s\nnegate: %s\noccupied_thresh: 0.65\nfree_thresh: 0.196\n%s' \
    "$2" "$3" "$4" "${5:-}" >"$1"
}

# desk_geojson <file> <desk height_m>
desk_geojson() {
  printf '%s\n' '{"type": "FeatureCollection", "frame": "map", "features": [' \
    ' {"type": "Feature", "properties": {"kind": "structure", "structure": "furniture", "class": "desk", "height_m": '"$2"'},' \
    '  "geometry": {"type": "Polygon", "coordinates": [[[0.1, 0.15], [0.2, 0.15], [0.2, 0.25], [0.1, 0.25], [0.1, 0.15]]]}}]}' >"$1"
}

# Runs the built qaview-prior on a tiny hand-made world: a 5 × 5 map of 0.05 m cells with two
# occupied cells and a closed door along the bottom row (5 cells), so 2·40 + 5·40 = 280 voxels of
# 0.05 m up to 2.0 m. Checks the summary line, the written file, determinism for a seed, and the
# exit codes of usage and input errors (no file left behind).
# Arguments: -DQAVIEW_PRIOR=<tool> -DQAVIEW_KB=<qaview-kb> -DWORK_DIR=<scratch folder, recreated>
cmake_minimum_required(VERSION 3.16)
include("${CMAKE_CURRENT_LIST_DIR}/../support/tool_test.cmake")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# The image's top row is the maximum y: cells (3, 2) and (1, 1) are rows 2 and 3.
file(WRITE "${WORK_DIR}/tiny.pgm"
  "P2\n5 5\n255\n254 254 254 254 254\n254 254 254 254 254\n254 254 254 0 254\n254 0 254 254 254\n254 254 254 254 254\n")
file(WRITE "${WORK_DIR}/tiny.yaml"
  "image: tiny.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
file(WRITE "${WORK_DIR}/tiny.geojson"
  "{\"type\": \"FeatureCollection\", \"frame\": \"map\", \"features\": [\n"
  " {\"type\": \"Feature\", \"properties\": {\"kind\": \"structure\", \"structure\": \"door\", \"state\": \"closed\"},\n"
  "  \"geometry\": {\"type\": \"LineString\", \"coordinates\": [[0.0125, 0.025], [0.2375, 0.025]]}},\n"
  " {\"type\": \"Feature\", \"properties\": {\"kind\": \"structure\", \"structure\": \"furniture\", \"class\": \"desk\"},\n"
  "  \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[[0.1, 0.15], [0.2, 0.15], [0.2, 0.25], [0.1, 0.25], [0.1, 0.15]]]}}]}\n")
file(WRITE "${WORK_DIR}/locations.csv" "symbol,category,names\nroom,office,room\n")
file(WRITE "${WORK_DIR}/targets.csv" "symbol,kind,names\nperson,person,person\n")
file(WRITE "${WORK_DIR}/people.csv" "name,aliases,office\nAnna,,room\n")
execute_process(COMMAND "${QAVIEW_KB}" import --people "${WORK_DIR}/people.csv" --locations "${WORK_DIR}/locations.csv"
                        --targets "${WORK_DIR}/targets.csv" --out "${WORK_DIR}/kb.sqlite" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "qaview-kb import failed (${rc})")
endif()
file(WRITE "${WORK_DIR}/world.yaml" "map: tiny.yaml\nsemantics: tiny.geojson\nknowledge: kb.sqlite\n")

# Walls, door and a desk: 280 voxels + 4 desk columns of 0.75 ± 0.03 m (12..18 voxels each).
qaview_run(0 "${QAVIEW_PRIOR}" --world "${WORK_DIR}/world.yaml" --out "${WORK_DIR}/a.bt" --seed 3)
expect_matches("${out}" "^wrote [^\n]*a.bt: ([0-9]+) occupied voxels of 0.05 m, bounds x \\[0.00, 0.25\\] y \\[0.00, 0.25\\] z \\[0.00, 2.00\\] m\n$")
string(REGEX MATCH "([0-9]+) occupied" count "${out}")
set(count "${CMAKE_MATCH_1}")
math(EXPR desk "${count} - 280")
math(EXPR per_column "${desk} / 4")
math(EXPR rest "${desk} % 4")
if(NOT rest EQUAL 0 OR per_column LESS 12 OR per_column GREATER 18)
  message(FATAL_ERROR "expected 280 + 4 equal desk columns of 12..18 voxels, got ${count}")
endif()

# The same seed writes the same file; .ot works too.
qaview_run(0 "${QAVIEW_PRIOR}" --world "${WORK_DIR}/world.yaml" --out "${WORK_DIR}/b.bt" --seed 3)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK_DIR}/a.bt" "${WORK_DIR}/b.bt" RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "the same seed gave different files")
endif()
qaview_run(0 "${QAVIEW_PRIOR}" --world "${WORK_DIR}/world.yaml" --out "${WORK_DIR}/a.ot" --seed 3)
expect_matches("${out}" "a.ot: ${count} occupied voxels")

# Errors: missing option (2), bad extension and missing world (1), and no output file.
qaview_run(2 "${QAVIEW_PRIOR}" --out "${WORK_DIR}/c.bt")
qaview_run(2 "${QAVIEW_PRIOR}" --world "${WORK_DIR}/world.yaml" --out "${WORK_DIR}/c.bt" --seed minus-one)
qaview_run(1 "${QAVIEW_PRIOR}" --world "${WORK_DIR}/world.yaml" --out "${WORK_DIR}/c.txt")
expect_matches("${err}" "extension must be .bt or .ot")
qaview_run(1 "${QAVIEW_PRIOR}" --world "${WORK_DIR}/missing.yaml" --out "${WORK_DIR}/c.bt")
expect_matches("${err}" "missing.yaml")
foreach(f c.bt c.txt)
  if(EXISTS "${WORK_DIR}/${f}")
    message(FATAL_ERROR "a failed run left ${f}")
  endif()
endforeach()

# Runs the built qaview-parse: --kb (SQLite made with qaview-kb), --csv, --world, --json, --eval,
# exit codes and usage errors. Fails (FATAL_ERROR) on a wrong exit code or output.
# Arguments: -DQAVIEW_PARSE=<tool> -DQAVIEW_KB=<qaview-kb> -DSOURCE_DIR=<project> -DWORK_DIR=<scratch, recreated>
cmake_minimum_required(VERSION 3.16)
include("${CMAKE_CURRENT_LIST_DIR}/../support/tool_test.cmake")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(data "${SOURCE_DIR}/examples/building/data")

qaview_run(0 "${QAVIEW_KB}" import --people "${data}/people.csv" --locations "${data}/locations.csv"
    --targets "${data}/targets.csv" --out "${WORK_DIR}/kb.sqlite")

# One question, text and JSON, from the SQLite knowledge base alone.
qaview_run(0 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite" "Is Mike Chung in his office?")
expect_contains("${out}" "(cse101, person)")
qaview_run(0 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite" --json "Was the conference room occupied?")
expect_contains("${out}" "\"valid\": true")
expect_contains("${out}" "\"tense\": \"past\"")
expect_contains("${out}" "\"location\": \"conference_room\"")
expect_contains("${out}" "\"target\": \"occupied\"")
# Not a valid question: exit code 3 with the reason.
qaview_run(3 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite" --json "Where is Tom?")
expect_contains("${out}" "\"verdict\": \"whole-building\"")
qaview_run(3 "${QAVIEW_PARSE}" --csv "${data}" "What time is it?")
expect_contains("${out}" "not-information")

# --world: the manifest names the knowledge base (the other files need not be read).
file(WRITE "${WORK_DIR}/world.yaml" "map: floor.yaml\nsemantics: floor.geojson\nknowledge: kb.sqlite\n")
qaview_run(0 "${QAVIEW_PARSE}" --world "${WORK_DIR}/world.yaml" "Is there food in the kitchen?")
expect_contains("${out}" "(kitchen, food)")

# --eval prints the paper's metrics.
qaview_run(0 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite" --eval "${SOURCE_DIR}/examples/corpus/questions.json")
foreach(line "valid-question accuracy:" "precision:" "recall:" "TP " "descriptor accuracy")
  expect_contains("${out}" "${line}")
endforeach()

# Errors and usage.
qaview_run(1 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/missing.sqlite" "Is Tom in?")
qaview_run(2 "${QAVIEW_PARSE}" "Is Tom in?")
qaview_run(2 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite")
qaview_run(2 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite" --csv "${data}" "Is Tom in?")
qaview_run(1 "${QAVIEW_PARSE}" --kb "${WORK_DIR}/kb.sqlite" --eval "${WORK_DIR}/missing.json")

# Runs the built qaview-kb: import of small CSV files, then list; a bad CSV file; usage errors.
# Fails (FATAL_ERROR) on a wrong exit code, a wrong output or a file left where none belongs.
# Arguments: -DQAVIEW_KB=<path of the tool> -DWORK_DIR=<scratch folder, recreated>
cmake_minimum_required(VERSION 3.16)
include("${CMAKE_CURRENT_LIST_DIR}/../support/tool_test.cmake")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

file(WRITE "${WORK_DIR}/locations.csv"
  "symbol,category,names\n"
  "cse101,office,room 101;office 101\n"
  "kitchen,kitchen,\"kitchen;coffee room, downstairs\"\n")
file(WRITE "${WORK_DIR}/targets.csv"
  "symbol,kind,names\r\n"
  "person,person,person;someone\r\n"
  "food,object,food;snacks\r\n")
file(WRITE "${WORK_DIR}/people.csv"
  "name,aliases,office\n"
  "\"Chung, Michael\",Mike;Dr. Chung,cse101\n"
  "Anna Kim,,\n")
file(WRITE "${WORK_DIR}/people_bad.csv"
  "name,aliases,office\n"
  "Anna Kim,Anna,cse999\n")

set(csv --people "${WORK_DIR}/people.csv" --locations "${WORK_DIR}/locations.csv" --targets "${WORK_DIR}/targets.csv")

# Import, then list: the person, its aliases and office, the locations and targets.
qaview_run(0 "${QAVIEW_KB}" import ${csv} --out "${WORK_DIR}/kb.sqlite")
expect_contains("${out}" "2 locations, 2 targets, 2 people")
if(NOT EXISTS "${WORK_DIR}/kb.sqlite")
  message(FATAL_ERROR "import did not write kb.sqlite")
endif()
qaview_run(0 "${QAVIEW_KB}" list --kb "${WORK_DIR}/kb.sqlite")
expect_contains("${out}" "Chung, Michael  aliases: Mike; Dr. Chung  office: cse101")
expect_contains("${out}" "Anna Kim  aliases: -  office: -")
expect_contains("${out}" "kitchen  [kitchen]  kitchen; coffee room, downstairs")
expect_contains("${out}" "food  [object]  food; snacks")

# A bad CSV file: exit code 1, the error names the file, line and column; no output file.
qaview_run(1 "${QAVIEW_KB}" import --people "${WORK_DIR}/people_bad.csv" --locations "${WORK_DIR}/locations.csv"
         --targets "${WORK_DIR}/targets.csv" --out "${WORK_DIR}/bad.sqlite")
expect_contains("${err}" "people_bad.csv: line 2, column 15: office: 'cse999' is not a location")
if(EXISTS "${WORK_DIR}/bad.sqlite")
  message(FATAL_ERROR "a failed import left bad.sqlite")
endif()

# Usage errors exit with 2; a missing knowledge base with 1.
qaview_run(2 "${QAVIEW_KB}" import ${csv})
qaview_run(2 "${QAVIEW_KB}" frobnicate)
qaview_run(2 "${QAVIEW_KB}")
qaview_run(1 "${QAVIEW_KB}" list --kb "${WORK_DIR}/missing.sqlite")
expect_contains("${err}" "missing.sqlite: file not found")

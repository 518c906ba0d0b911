# Runs the built qaview-kb: import of small CSV files, then list; a bad CSV file; usage errors.
# Fails (FATAL_ERROR) on a wrong exit code, a wrong output or a file left where none belongs.
# Arguments: -DQAVIEW_KB=<path of the tool> -DWORK_DIR=<scratch folder, recreated>
cmake_minimum_required(VERSION 3.16)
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

# run_tool(<expected exit code> <args>...): runs the tool, sets out / err in the caller.
function(run_tool expected)
  execute_process(COMMAND "${QAVIEW_KB}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc STREQUAL "${expected}")
    message(FATAL_ERROR "qaview-kb ${ARGN}: exit code ${rc}, expected ${expected}\nstdout:\n${stdout}\nstderr:\n${stderr}")
  endif()
  set(out "${stdout}" PARENT_SCOPE)
  set(err "${stderr}" PARENT_SCOPE)
endfunction()

function(expect_contains text what)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected to find '${what}' in:\n${text}")
  endif()
endfunction()

set(csv --people "${WORK_DIR}/people.csv" --locations "${WORK_DIR}/locations.csv" --targets "${WORK_DIR}/targets.csv")

# Import, then list: the person, its aliases and office, the locations and targets.
run_tool(0 import ${csv} --out "${WORK_DIR}/kb.sqlite")
expect_contains("${out}" "2 locations, 2 targets, 2 people")
if(NOT EXISTS "${WORK_DIR}/kb.sqlite")
  message(FATAL_ERROR "import did not write kb.sqlite")
endif()
run_tool(0 list --kb "${WORK_DIR}/kb.sqlite")
expect_contains("${out}" "Chung, Michael  aliases: Mike; Dr. Chung  office: cse101")
expect_contains("${out}" "Anna Kim  aliases: -  office: -")
expect_contains("${out}" "kitchen  [kitchen]  kitchen; coffee room, downstairs")
expect_contains("${out}" "food  [object]  food; snacks")

# A bad CSV file: exit code 1, the error names the file, line and column; no output file.
run_tool(1 import --people "${WORK_DIR}/people_bad.csv" --locations "${WORK_DIR}/locations.csv"
         --targets "${WORK_DIR}/targets.csv" --out "${WORK_DIR}/bad.sqlite")
expect_contains("${err}" "people_bad.csv: line 2, column 15: office: 'cse999' is not a location")
if(EXISTS "${WORK_DIR}/bad.sqlite")
  message(FATAL_ERROR "a failed import left bad.sqlite")
endif()

# Usage errors exit with 2; a missing knowledge base with 1.
run_tool(2 import ${csv})
run_tool(2 frobnicate)
run_tool(2)
run_tool(1 list --kb "${WORK_DIR}/missing.sqlite")
expect_contains("${err}" "missing.sqlite: file not found")

# Runs the built qaview-patrol and qaview-recall on the example building (seed 1): a patrol north
# along the central corridor past the breakout area, then past-tense questions answered from the
# memory (the JSON's fields, the answer image and the Fig. 6 picture), the statuses memory empty
# (--at before the patrol), not visible (the viewpoints that would see it named) and not
# retrospective, the verdicts with --detector (yes with the time of the image, not checked for a
# state or without a detector, cannot tell when nothing stored shows the location), determinism
# of the patrol for a seed, and the exit codes of usage and input errors (no file left behind).
# Arguments: -DQAVIEW_PATROL=<tool> -DQAVIEW_RECALL=<tool> -DMAKE_BUILDING=<qaview-make-building>
#            -DWORK_DIR=<scratch folder>
cmake_minimum_required(VERSION 3.19)
include("${CMAKE_CURRENT_LIST_DIR}/../support/tool_test.cmake")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# expect_json_member(<file> <member> <expected>): fails unless the JSON file's top-level member is that.
function(expect_json_member file member expected)
  file(READ "${file}" j)
  string(JSON v GET "${j}" ${member})
  if(NOT v STREQUAL "${expected}")
    message(FATAL_ERROR "${file}: ${member} is ${v}, expected ${expected}")
  endif()
endfunction()
qaview_run(0 "${MAKE_BUILDING}" --out "${WORK_DIR}/b" --seed 1)
set(w "${WORK_DIR}/b/world.yaml")
set(mem "${WORK_DIR}/mem.sqlite")

# Usage errors (2): no goals, two kinds of goals, a malformed route; nothing created.
qaview_run(2 "${QAVIEW_PATROL}" --world "${w}" --memory "${mem}")
qaview_run(2 "${QAVIEW_PATROL}" --world "${w}" --memory "${mem}" --tour --places 3)
qaview_run(2 "${QAVIEW_PATROL}" --world "${w}" --memory "${mem}" --route "19.1,5.5 19.1")
# Recall from a memory that does not exist: an error naming it (1).
qaview_run(1 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was the breakout area occupied?"
           --image "${WORK_DIR}/x.png")
expect_contains("${err}" "mem.sqlite")
if(EXISTS "${mem}")
  message(FATAL_ERROR "a failed run created ${mem}")
endif()

# The patrol: north along the central corridor from its south end (points separated by a space:
# a ';' would split the CMake argument).
set(route "19.1,5.5 19.1,16.5")
qaview_run(0 "${QAVIEW_PATROL}" --world "${w}" --memory "${mem}" --start 19.1,5.5,1.5708 --route "${route}")
expect_matches("${out}" "patrol: 2 of 2 goals reached")
expect_matches("${out}" "recorded [1-9][0-9]* images \\(0 failures\\)")
if(NOT EXISTS "${mem}.m3d.bt")
  message(FATAL_ERROR "the patrol saved no M3D beside the memory")
endif()
file(GLOB first_images "${WORK_DIR}/mem.images/*.png")
list(LENGTH first_images n_images)
if(n_images LESS 5)
  message(FATAL_ERROR "the patrol stored only ${n_images} images")
endif()

# The same route and seed in another memory store the same images (named by their content).
qaview_run(0 "${QAVIEW_PATROL}" --world "${w}" --memory "${WORK_DIR}/again.sqlite" --start 19.1,5.5,1.5708
           --route "${route}")
file(GLOB second_images RELATIVE "${WORK_DIR}/again.images" "${WORK_DIR}/again.images/*.png")
file(GLOB first_names RELATIVE "${WORK_DIR}/mem.images" "${WORK_DIR}/mem.images/*.png")
if(NOT first_names STREQUAL second_images)
  message(FATAL_ERROR "the same patrol stored other images:\n${first_names}\n${second_images}")
endif()

# A past-tense question: answered from memory, with the image, the JSON and the figure.
qaview_run(0 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was the breakout area occupied?"
           --image "${WORK_DIR}/answer.png" --json "${WORK_DIR}/answer.json" --png "${WORK_DIR}/figure.png")
expect_contains("${out}" "status: answered")
expect_contains("${out}" "best visited viewpoint")
set(first_out "${out}")
png_size("${WORK_DIR}/answer.png" s)
if(NOT s STREQUAL "640x480")
  message(FATAL_ERROR "answer.png is ${s}, expected 640x480")
endif()
file(READ "${WORK_DIR}/answer.json" j)
string(JSON status GET "${j}" status)
string(JSON location GET "${j}" descriptor location)
string(JSON retro GET "${j}" retrospective)
string(JSON image GET "${j}" image)
string(JSON time GET "${j}" time)
string(JSON best GET "${j}" viewpoint viewpoint_id)
string(JSON best_score GET "${j}" viewpoint score)
string(JSON would_go GET "${j}" would_go viewpoint_id)
foreach(k x y theta)
  string(JSON v GET "${j}" viewpoint ${k})
endforeach()
if(NOT status STREQUAL "answered" OR NOT location STREQUAL "breakout_area" OR NOT retro STREQUAL "ON")
  message(FATAL_ERROR "answer.json: status ${status}, location ${location}, retrospective ${retro}")
endif()
if(NOT image STREQUAL "${WORK_DIR}/answer.png")
  message(FATAL_ERROR "answer.json names the image ${image}")
endif()
if(NOT time MATCHES "^20[0-9][0-9]-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-5][0-9]\\.[0-9][0-9][0-9]Z$")
  message(FATAL_ERROR "answer.json: time ${time} is not ISO 8601")
endif()
png_size("${WORK_DIR}/figure.png" s)
if(NOT s MATCHES "^[0-9]+x[0-9]+$")
  message(FATAL_ERROR "figure.png: ${s}")
endif()

# The stored images checked with the simulated detector (the default, noisy; and exact): Anna Kim
# is in the breakout area, so yes, and the answer line says when the image showing her was taken.
foreach(detector noisy exact)
  qaview_run(0 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was there anyone in the breakout area?"
             --image "${WORK_DIR}/yes.png" --json "${WORK_DIR}/yes.json" --no-would-go --detector ${detector})
  expect_matches("${out}" "^Yes: person seen in breakout_area \\(image taken 20[0-9-]+T[0-9:.]+Z at viewpoint [0-9]+, ")
  file(READ "${WORK_DIR}/yes.json" j)
  string(JSON verdict GET "${j}" verdict)
  string(JSON time GET "${j}" time)
  string(JSON answer GET "${j}" answer)
  string(JSON n_evidence LENGTH "${j}" evidence)
  math(EXPR last "${n_evidence} - 1")
  string(JSON decisive GET "${j}" evidence ${last} decisive)
  string(JSON decisive_time GET "${j}" evidence ${last} time)
  if(NOT verdict STREQUAL "yes" OR NOT decisive STREQUAL "ON" OR NOT decisive_time STREQUAL time)
    message(FATAL_ERROR "yes.json (${detector}): verdict ${verdict}, decisive ${decisive} at ${decisive_time}, time ${time}")
  endif()
  expect_contains("${answer}" "image taken ${time}")
  expect_contains("${out}" "status: answered")
endforeach()
# Without a detector (no truth needed: a missing one is not read) the stored image is the answer.
qaview_run(0 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was there anyone in the breakout area?"
           --image "${WORK_DIR}/plain.png" --json "${WORK_DIR}/plain.json" --no-would-go --detector none
           --truth "${WORK_DIR}/no-truth.bt")
expect_matches("${out}" "^Image of viewpoint [0-9]+ taken .*not checked: no detector")
expect_json_member("${WORK_DIR}/plain.json" verdict "not_checked")
# A state the detector cannot see keeps the stored image, and says why.
expect_contains("${first_out}" "not checked: the detector cannot see 'occupied'")
# With a detector a missing truth is an error naming it (1); an unknown detector bad usage (2).
qaview_run(1 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was there anyone in the breakout area?"
           --image "${WORK_DIR}/x.png" --truth "${WORK_DIR}/no-truth.bt")
expect_contains("${err}" "no-truth.bt")
qaview_run(2 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was there anyone in the breakout area?"
           --image "${WORK_DIR}/x.png" --detector fuzzy)
expect_contains("${err}" "detector")

# Not in the past tense: still answered from memory, and said so.
qaview_run(0 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Is the breakout area occupied?"
           --image "${WORK_DIR}/now.png" --json "${WORK_DIR}/now.json" --no-would-go)
file(READ "${WORK_DIR}/now.json" j)
string(JSON retro GET "${j}" retrospective)
string(JSON message GET "${j}" message)
if(NOT retro STREQUAL "OFF")
  message(FATAL_ERROR "now.json: retrospective ${retro}")
endif()
expect_contains("${message}" "not in the past tense")

# As of a time before the patrol: the memory was empty (4); the JSON is written, the image not.
qaview_run(4 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was the breakout area occupied?"
           --at 2020-01-01T00:00:00Z --image "${WORK_DIR}/x.png" --json "${WORK_DIR}/empty.json" --no-would-go)
expect_contains("${err}" "memory_empty")
file(READ "${WORK_DIR}/empty.json" j)
string(JSON status GET "${j}" status)
string(JSON at GET "${j}" at)
if(NOT status STREQUAL "memory_empty" OR NOT at STREQUAL "2020-01-01T00:00:00.000Z")
  message(FATAL_ERROR "empty.json: status ${status}, at ${at}")
endif()

# A location no visited viewpoint sees (4): the viewpoints that would see it are named.
qaview_run(4 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was there mail in the mail room?"
           --image "${WORK_DIR}/x.png" --json "${WORK_DIR}/unseen.json" --png "${WORK_DIR}/unseen.png")
expect_contains("${err}" "not_visible")
expect_matches("${err}" "viewpoints [0-9]+(, [0-9]+)* would")
expect_matches("${out}" "^Cannot tell whether mail was in mail_room: none of the [0-9]+ visited viewpoints")
file(READ "${WORK_DIR}/unseen.json" j)
string(JSON status GET "${j}" status)
string(JSON n_would_see LENGTH "${j}" would_see)
if(NOT status STREQUAL "not_visible" OR n_would_see EQUAL 0)
  message(FATAL_ERROR "unseen.json: status ${status}, ${n_would_see} viewpoints would see it")
endif()

# Errors (1): a time in the future, another map's memory (another topological map's seed), a
# bad time (2); nothing written.
qaview_run(1 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was the breakout area occupied?"
           --at 2999-01-01T00:00:00Z --image "${WORK_DIR}/x.png")
expect_contains("${err}" "at")
qaview_run(1 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" --seed 2 "Was the breakout area occupied?"
           --image "${WORK_DIR}/x.png")
expect_contains("${err}" "another map")
qaview_run(2 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was the breakout area occupied?"
           --at yesterday --image "${WORK_DIR}/x.png")
# The output policy, before any work: an output that is an input, a memory in a missing folder.
qaview_run(1 "${QAVIEW_RECALL}" --world "${w}" --memory "${mem}" "Was the breakout area occupied?"
           --image "${WORK_DIR}/x.png" --json "${w}")
expect_contains("${err}" "world.yaml")
qaview_run(1 "${QAVIEW_PATROL}" --world "${w}" --memory "${WORK_DIR}/missing/m.sqlite" --tour)
expect_contains("${err}" "missing")
qaview_run(1 "${QAVIEW_PATROL}" --world "${w}" --memory "${w}" --tour)
file(GLOB left "${WORK_DIR}/x*" "${WORK_DIR}/*.tmp-*" "${WORK_DIR}/missing")
if(left)
  message(FATAL_ERROR "a failed run left ${left}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")

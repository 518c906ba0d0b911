# Runs the built qaview-ask on the example building (seed 1) with the depth camera's size and
# rate set (--depth 80x60@4): the answer, and one frame integrated per 0.25 simulated seconds
# with none dropped (the trace's timing); --real-time runs (a 5 s budget: not answered, exit 4);
# a malformed --depth is bad usage naming the option, with nothing written.
# Arguments: -DQAVIEW_ASK=<tool> -DMAKE_BUILDING=<qaview-make-building> -DWORK_DIR=<scratch folder>
cmake_minimum_required(VERSION 3.19)
include("${CMAKE_CURRENT_LIST_DIR}/../support/tool_test.cmake")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
qaview_run(0 "${MAKE_BUILDING}" --out "${WORK_DIR}/b" --seed 1)
set(w "${WORK_DIR}/b/world.yaml")
set(q "Is there food in the kitchen?")

# Bad --depth values: usage errors (2) naming the option and the form, nothing written.
foreach(bad 640x480 0x480@30 640x480@0 640xA@30 640x480@30Hz)
  qaview_run(2 "${QAVIEW_ASK}" --world "${w}" "${q}" --image "${WORK_DIR}/x.png" --depth ${bad})
  expect_contains("${err}" "--depth")
  expect_contains("${err}" "WIDTHxHEIGHT@HZ")
endforeach()
if(EXISTS "${WORK_DIR}/x.png")
  message(FATAL_ERROR "a refused run wrote ${WORK_DIR}/x.png")
endif()

# A smaller camera at twice the default rate: the same answer, a frame every 0.25 s, none dropped.
qaview_run(0 "${QAVIEW_ASK}" --world "${w}" --seed 1 "${q}" --image "${WORK_DIR}/a.png" --trace "${WORK_DIR}/t.json"
           --depth 80x60@4)
expect_contains("${out}" "Yes: food seen in kitchen")
file(READ "${WORK_DIR}/t.json" j)
string(JSON frames GET "${j}" timing frames)
string(JSON dropped GET "${j}" timing frames_dropped)
string(JSON sim GET "${j}" sim_time_s)
if(NOT dropped EQUAL 0)
  message(FATAL_ERROR "${dropped} frames dropped at 4 Hz on the simulated clock")
endif()
# Frames at 0, 0.25, ... up to the end: 4 * sim_time_s + 1, within one (the integer part of 4 s).
string(REGEX REPLACE "\\..*" "" whole "${sim}")
math(EXPR expected "4 * ${whole} + 1")
math(EXPR off "${frames} - ${expected}")
if(off LESS 0 OR off GREATER 4)
  message(FATAL_ERROR "${frames} frames in ${sim} s at 4 Hz (expected about ${expected})")
endif()
expect_contains("${out}" "${frames} depth frames")

# In real time (the world paced by the loop's wall time): it runs; a 5 s budget ends it unanswered.
qaview_run(4 "${QAVIEW_ASK}" --world "${w}" --seed 1 "${q}" --image "${WORK_DIR}/r.png" --real-time --max-time 5)
expect_contains("${out}" "depth frames")
file(REMOVE_RECURSE "${WORK_DIR}")

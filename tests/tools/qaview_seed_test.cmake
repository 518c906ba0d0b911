# Every tool that drives the simulated robot or its cameras refuses `--seed -1` as bad usage
# (exit code 2, the message naming --seed) before it reads anything: boost would otherwise wrap
# "-1" to 2^64 - 1. The world does not exist, so a tool that took the seed would fail reading it
# (exit code 1) instead.
# Arguments: -DQAVIEW_ASK=<tool> -DQAVIEW_PATROL=<tool> -DQAVIEW_RECALL=<tool> -DQAVIEW_SERVE=<tool>
#            -DQAVIEW_RENDER=<tool> -DWORK_DIR=<scratch folder>
cmake_minimum_required(VERSION 3.16)
include("${CMAKE_CURRENT_LIST_DIR}/../support/tool_test.cmake")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(w "${WORK_DIR}/missing.yaml")

qaview_run(2 "${QAVIEW_ASK}" --world "${w}" --image "${WORK_DIR}/x.png" --seed -1 "Is there food in the kitchen?")
expect_contains("${err}" "--seed")
qaview_run(2 "${QAVIEW_PATROL}" --world "${w}" --memory "${WORK_DIR}/mem.sqlite" --tour --seed -1)
expect_contains("${err}" "--seed")
qaview_run(2 "${QAVIEW_RECALL}" --world "${w}" --memory "${WORK_DIR}/mem.sqlite" --image "${WORK_DIR}/x.png" --seed -1
           "Was the kitchen busy?")
expect_contains("${err}" "--seed")
qaview_run(2 "${QAVIEW_SERVE}" --world "${w}" --port 0 --seed -1)
expect_contains("${err}" "--seed")
qaview_run(2 "${QAVIEW_RENDER}" --world "${w}" --pose 1,2,0 --image "${WORK_DIR}/x.png" --seed -1)
expect_contains("${err}" "--seed")
# A seed the tools take: the missing world is then the error (1), named.
qaview_run(1 "${QAVIEW_ASK}" --world "${w}" --image "${WORK_DIR}/x.png" --seed 7 "Is there food in the kitchen?")
expect_contains("${err}" "missing.yaml")
file(GLOB left "${WORK_DIR}/*")
if(left)
  message(FATAL_ERROR "a refused run left ${left}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")

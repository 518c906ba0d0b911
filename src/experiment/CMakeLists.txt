# Sources of the experiment module: Experiment I in simulation — the judge that decides from the
# ground truth whether a returned image answers its question, and the trial that runs the
# methods (qaview's loop, prior-only, nearest, the oracle) on one world.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/judge.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trial.cpp
  ${CMAKE_CURRENT_LIST_DIR}/nearest.cpp
)

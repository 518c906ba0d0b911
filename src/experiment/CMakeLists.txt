# Sources of the experiment module: Experiment I in simulation — the judge that decides from the
# ground truth whether a returned image answers its question.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/judge.cpp
)

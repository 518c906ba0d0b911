# Extra settings of the world tests. Each helper keeps to its own delimited block.

# --- knowledge base (helper "kb") ---------------------------------------------------------------
# test_world_knowledge_base writes non-qaview / wrong-version SQLite files with the SQLite API.
if(TARGET test_world_knowledge_base)
  target_link_libraries(test_world_knowledge_base PRIVATE SQLite::SQLite3)
endif()
# --- end knowledge base -------------------------------------------------------------------------

# Sources of the memory module: the crash-safe image memory (SQLite records, PNG files named by
# their hash), the recorder that fills it while the robot drives, patrols, and recall.
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/detail/sha256.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_memory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detail/image_folder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory_support.cpp
  ${CMAKE_CURRENT_LIST_DIR}/patrol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recall.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recall_output.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recall_verdict.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recorder.cpp
)
target_link_libraries(qaview PRIVATE OpenSSL::Crypto)

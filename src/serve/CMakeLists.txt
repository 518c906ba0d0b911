# Sources of the serve module: the web server (cpp-httplib, kept in these sources only) over a
# session, its JSON API, the question queue and the page's folder (web/).
# The serve component qaview::serve (src/CMakeLists.txt); QAVIEW_WITH_SERVE=OFF leaves it out.
if(NOT QAVIEW_WITH_SERVE)
  return()
endif()
target_sources(qaview_serve PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/question_queue.cpp
  ${CMAKE_CURRENT_LIST_DIR}/question_store.cpp
  ${CMAKE_CURRENT_LIST_DIR}/api_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/api.cpp
  ${CMAKE_CURRENT_LIST_DIR}/connection_gate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/server.cpp
)
# The page's files in the source tree, found by default_web_dir() when running from the build tree.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/server.cpp PROPERTIES
  COMPILE_DEFINITIONS "QAVIEW_SOURCE_WEB_DIR=\"${PROJECT_SOURCE_DIR}/web\"")
target_link_libraries(qaview_serve PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json SQLite::SQLite3)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/qaview/web)

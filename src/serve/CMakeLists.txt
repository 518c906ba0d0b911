# Sources of the serve module: the web server (cpp-httplib, kept in these sources only) over a
# session, its JSON API, the question queue and the page's folder (web/).
target_sources(qaview PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/question_queue.cpp
  ${CMAKE_CURRENT_LIST_DIR}/question_store.cpp
  ${CMAKE_CURRENT_LIST_DIR}/api_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/api.cpp
  ${CMAKE_CURRENT_LIST_DIR}/server.cpp
)
# The page's files in the source tree, found by default_web_dir() when running from the build tree.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/server.cpp PROPERTIES
  COMPILE_DEFINITIONS "QAVIEW_SOURCE_WEB_DIR=\"${PROJECT_SOURCE_DIR}/web\"")
target_link_libraries(qaview PRIVATE PkgConfig::HTTPLIB)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/qaview/web)

# Thin command-line tools: parse options, call the library, write files, map status to exit code.
add_library(qaview_tool_support STATIC support/tool_support.cpp support/simulated_robot_options.cpp)
target_link_libraries(qaview_tool_support PUBLIC qaview::qaview Boost::program_options)
target_include_directories(qaview_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
qaview_set_warnings(qaview_tool_support)

# qaview_add_tool(<name>): tools/<name>.cpp → executable <name>, installed.
function(qaview_add_tool name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE qaview_tool_support)
  qaview_set_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

foreach(tool qaview-info qaview-kb qaview-prior qaview-topomap qaview-score qaview-parse qaview-render
             qaview-ask qaview-recall qaview-patrol)
  qaview_add_tool(${tool})
endforeach()

# The components' tools link the component (skipped without it).
if(TARGET qaview::imdf)
  qaview_add_tool(qaview-import-imdf)
  target_link_libraries(qaview-import-imdf PRIVATE qaview::imdf)
else()
  message(STATUS "qaview: qaview-import-imdf skipped (QAVIEW_WITH_IMDF=OFF)")
endif()
if(TARGET qaview::serve)
  qaview_add_tool(qaview-serve)
  target_link_libraries(qaview-serve PRIVATE qaview::serve)
else()
  message(STATUS "qaview: qaview-serve skipped (QAVIEW_WITH_SERVE=OFF)")
endif()

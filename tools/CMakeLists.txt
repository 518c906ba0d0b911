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

foreach(tool qaview-info qaview-import-imdf qaview-kb qaview-prior qaview-topomap qaview-score qaview-parse qaview-render
             qaview-ask qaview-recall qaview-patrol qaview-serve)
  qaview_add_tool(${tool})
endforeach()

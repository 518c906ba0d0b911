# The library's components beside the core qaview::qaview: each is the target qaview_<name>
# (exported as qaview::<name>, built unless QAVIEW_WITH_<NAME>=OFF), its dependencies are the
# rows of cmake/dependencies.txt whose part is <name>, and its public headers are these paths
# under include/ (a folder ends with '/'), installed with it; qaview/<name>.hpp is its umbrella
# header. Everything else under include/qaview/ is the core's (qaview/qaview.hpp includes it).
# Read by cmake/qaviewInstall.cmake (installation, the package config) and tests/core (umbrellas).
set(QAVIEW_COMPONENTS serve imdf)
set(QAVIEW_COMPONENT_serve_HEADERS qaview/serve.hpp qaview/serve/)
set(QAVIEW_COMPONENT_imdf_HEADERS qaview/imdf.hpp qaview/world/imdf.hpp)

# qaview_component_of_header(<path under include/> <out>): the component a public header
# belongs to, or "core".
function(qaview_component_of_header header out)
  foreach(component IN LISTS QAVIEW_COMPONENTS)
    foreach(entry IN LISTS QAVIEW_COMPONENT_${component}_HEADERS)
      string(LENGTH "${entry}" length)
      string(SUBSTRING "${header}" 0 ${length} head)
      if(header STREQUAL entry OR (entry MATCHES "/$" AND head STREQUAL entry))
        set(${out} ${component} PARENT_SCOPE)
        return()
      endif()
    endforeach()
  endforeach()
  set(${out} core PARENT_SCOPE)
endfunction()

# Installs the core library and the components built (cmake/qaviewComponents.cmake), each with its
# public headers and its own export set, and the package config that finds them:
# find_package(qaview) gives the core only, find_package(qaview COMPONENTS serve imdf) the rest.
include_guard(GLOBAL)

include(CMakePackageConfigHelpers)
include(qaviewComponents)

set(_qaview_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/qaview)

# The core: the library and every public header that is no component's.
install(TARGETS qaview EXPORT qaviewTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_qaview_exclude "")
foreach(_qaview_component IN LISTS QAVIEW_COMPONENTS)
  foreach(_qaview_entry IN LISTS QAVIEW_COMPONENT_${_qaview_component}_HEADERS)
    string(REGEX REPLACE "/$" "" _qaview_entry "${_qaview_entry}")
    string(REPLACE "." "\\." _qaview_entry "${_qaview_entry}")
    list(APPEND _qaview_exclude REGEX "/include/${_qaview_entry}$" EXCLUDE)
  endforeach()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/qaview DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" ${_qaview_exclude})
install(EXPORT qaviewTargets NAMESPACE qaview:: DESTINATION ${_qaview_package_dir})

# The components built: library, headers, export set qaview_<name>Targets.
set(QAVIEW_BUILT_COMPONENTS "")
foreach(_qaview_component IN LISTS QAVIEW_COMPONENTS)
  if(NOT TARGET qaview_${_qaview_component})
    continue()
  endif()
  list(APPEND QAVIEW_BUILT_COMPONENTS ${_qaview_component})
  install(TARGETS qaview_${_qaview_component} EXPORT qaview_${_qaview_component}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT qaview_${_qaview_component}Targets NAMESPACE qaview:: DESTINATION ${_qaview_package_dir})
  foreach(_qaview_entry IN LISTS QAVIEW_COMPONENT_${_qaview_component}_HEADERS)
    if(_qaview_entry MATCHES "^(.*)/([^/]+)/$")
      install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/${CMAKE_MATCH_1}/${CMAKE_MATCH_2}
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${CMAKE_MATCH_1} FILES_MATCHING PATTERN "*.hpp")
    else()
      get_filename_component(_qaview_dir "${_qaview_entry}" DIRECTORY)
      install(FILES ${PROJECT_SOURCE_DIR}/include/${_qaview_entry} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${_qaview_dir})
    endif()
  endforeach()
endforeach()

# The package config's find calls, from cmake/dependencies.txt (read by qaviewDependencies.cmake):
# the rows a consumer needs always ('public'), and with a static library also the 'static' ones.
function(qaview_config_dependencies part indent out)
  set(code "")
  foreach(n IN LISTS QAVIEW_DEPENDENCY_ROWS)
    set(consumer "${QAVIEW_DEPENDENCY_${n}_CONSUMER}")
    if(NOT QAVIEW_DEPENDENCY_${n}_PART STREQUAL part OR NOT QAVIEW_DEPENDENCY_${n}_KIND OR NOT consumer
       OR (consumer STREQUAL "static" AND BUILD_SHARED_LIBS))
      continue()
    endif()
    string(REPLACE " " "," debian "${QAVIEW_DEPENDENCY_${n}_DEBIAN}")
    list(JOIN QAVIEW_DEPENDENCY_${n}_ARGUMENTS " " arguments)
    string(APPEND code "${indent}_qaview_dependency(${part} ${debian} ${QAVIEW_DEPENDENCY_${n}_KIND} "
                       "${QAVIEW_DEPENDENCY_${n}_NAME} ${arguments})\n")
  endforeach()
  string(REGEX REPLACE " \\)\n" ")\n" code "${code}")
  string(REGEX REPLACE "\n$" "" code "${code}")
  set(${out} "${code}" PARENT_SCOPE)
endfunction()
qaview_config_dependencies(core "" QAVIEW_CONFIG_CORE_DEPENDENCIES)
set(QAVIEW_CONFIG_COMPONENT_DEPENDENCIES "")
foreach(_qaview_component IN LISTS QAVIEW_COMPONENTS)
  qaview_config_dependencies(${_qaview_component} "      " _qaview_code)
  if(NOT _qaview_code)
    set(_qaview_code "      # (none: its dependencies are private to its shared library)")
  endif()
  string(APPEND QAVIEW_CONFIG_COMPONENT_DEPENDENCIES
    "    if(_qaview_component STREQUAL \"${_qaview_component}\")\n${_qaview_code}\n    endif()\n")
endforeach()
string(REGEX REPLACE "\n$" "" QAVIEW_CONFIG_COMPONENT_DEPENDENCIES "${QAVIEW_CONFIG_COMPONENT_DEPENDENCIES}")

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/qaviewConfig.cmake.in
  ${PROJECT_BINARY_DIR}/qaviewConfig.cmake
  INSTALL_DESTINATION ${_qaview_package_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/qaviewConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/qaviewConfig.cmake ${PROJECT_BINARY_DIR}/qaviewConfigVersion.cmake
  DESTINATION ${_qaview_package_dir})

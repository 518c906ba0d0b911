# Installs the current build into a temporary prefix, configures one consumer project against it
# with find_package(qaview), builds it and runs it — the way another robot project uses qaview:
#   CONSUMER=embed                  examples/embed: find_package(qaview REQUIRED), the core only
#   CONSUMER=consumers/serve_imdf   find_package(qaview REQUIRED COMPONENTS serve imdf)
# LIBRARIES=absent checks that neither the consumer's compile and link commands (the build's
# verbose output) nor `ldd` of its program name cpp-httplib's or PROJ's libraries (libcpp-httplib,
# libproj); LIBRARIES=present that `ldd` names both (the check is not blind). CORE_ONLY=ON (a build
# with QAVIEW_WITH_SERVE=OFF and QAVIEW_WITH_IMDF=OFF) also checks that configuring qaview did not
# look for either, and that asking the installed package for a component fails, saying why.
# Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR, CXX, GENERATOR, CONSUMER; BUILD_TYPE, SANITIZE,
# LAUNCHER, LIBRARIES, CORE_ONLY.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR CXX GENERATOR CONSUMER)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "installed_consumer.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${step}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

# cpp-httplib's and PROJ's libraries, as a link command or ldd names them.
set(component_libraries "(libcpp-httplib|-lcpp-httplib|libproj\\.|-lproj( |$))")

if(CONSUMER STREQUAL "embed")
  set(exe_name qaview-embed)
  set(expected "room: 11\\.31 m2, 4524 cells" "line robot: reached x = 3\\.00 m"
               "closed loop: answered at x = [0-9.]+ m, y = 1\\.50 m")
elseif(CONSUMER STREQUAL "consumers/serve_imdf")
  set(exe_name qaview-consumer-serve-imdf)
  set(expected "imdf: anchor fit scale 1\\.000, rotation -?0\\.00 deg" "serve: the page's folder found")
else()
  message(FATAL_ERROR "installed_consumer.cmake: unknown CONSUMER '${CONSUMER}'")
endif()

if(CORE_ONLY)
  # Configuring qaview did not even look for them: no cache entry of find_package(PROJ) or of
  # pkg-config's cpp-httplib.
  file(STRINGS "${BUILD_DIR}/CMakeCache.txt" looked REGEX "^(PROJ_DIR|HTTPLIB_|__pkg_config_checked_HTTPLIB)")
  if(looked)
    message(FATAL_ERROR "the core-only build looked for PROJ or cpp-httplib: ${looked}")
  endif()
  message(STATUS "the core-only build did not look for PROJ or cpp-httplib: ok")
endif()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
if(NOT EXISTS "${prefix}/include/qaview/qaview.hpp")
  message(FATAL_ERROR "the install has no include/qaview/qaview.hpp")
endif()

set(args -G "${GENERATOR}" "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_COMPILER=${CXX}")
if(BUILD_TYPE)
  list(APPEND args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
if(LAUNCHER)
  list(APPEND args "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
if(SANITIZE)
  # The library is instrumented: the consumer must link the sanitizer runtimes too.
  list(APPEND args "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-omit-frame-pointer"
       "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()

if(CORE_ONLY)
  # Asking a core-only install for the components fails at configure, naming the reason.
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumers/serve_imdf" -B "${WORK_DIR}/components"
                          ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX REPLACE "[ \t\n]+" " " err "${err}")  # CMake wraps the message
  if(rc EQUAL 0 OR NOT err MATCHES "component 'serve': this qaview was built without it \\(QAVIEW_WITH_SERVE=OFF\\)"
     OR NOT err MATCHES "component 'imdf': this qaview was built without it \\(QAVIEW_WITH_IMDF=OFF\\)")
    message(FATAL_ERROR "find_package(qaview COMPONENTS serve imdf) on a core-only install: rc ${rc}\n${out}\n${err}")
  endif()
  message(STATUS "find_package(qaview COMPONENTS serve imdf) on the core-only install fails, saying why: ok")
endif()

run("configure examples/${CONSUMER}" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/${CONSUMER}" -B "${WORK_DIR}/build" ${args})
run("build examples/${CONSUMER}" ${CMAKE_COMMAND} --build "${WORK_DIR}/build" --verbose)
set(commands "${last_output}")

file(GLOB exe "${WORK_DIR}/build/${exe_name}" "${WORK_DIR}/build/${exe_name}.exe")
if(NOT exe)
  message(FATAL_ERROR "examples/${CONSUMER} built no ${exe_name}")
endif()
run("run ${exe_name}" "${exe}")
message(STATUS "${exe_name}: ${last_output}")
foreach(line IN LISTS expected)
  if(NOT last_output MATCHES "${line}")
    message(FATAL_ERROR "unexpected ${exe_name} output (no '${line}'): ${last_output}")
  endif()
endforeach()

if(LIBRARIES)
  # The link command: the one line that writes the program.
  string(REPLACE "\n" ";" lines "${commands}")
  set(link "")
  foreach(line IN LISTS lines)
    if(line MATCHES "-o ${exe_name}( |$)")
      set(link "${line}")
    endif()
  endforeach()
  if(NOT link MATCHES "libqaview")
    message(FATAL_ERROR "no link command of ${exe_name} naming libqaview in the build's output:\n${commands}")
  endif()
  message(STATUS "link command of ${exe_name}: ${link}")
  find_program(LDD ldd)
  if(LDD)
    run("ldd ${exe_name}" ${LDD} "${exe}")
    set(ldd "${last_output}")
    string(REGEX MATCHALL "[^ \t\n]+\\.so[.0-9]*" ldd_names "${ldd}")
    list(REMOVE_DUPLICATES ldd_names)
    message(STATUS "ldd ${exe_name}: ${ldd_names}")
  else()
    message(STATUS "ldd not found: the check of the loaded libraries is skipped")
  endif()
  if(LIBRARIES STREQUAL "absent")
    if(commands MATCHES "${component_libraries}")
      message(FATAL_ERROR "the build commands of ${exe_name} name ${CMAKE_MATCH_1}:\n${commands}")
    endif()
    if(LDD AND ldd MATCHES "${component_libraries}")
      message(FATAL_ERROR "ldd ${exe_name} names ${CMAKE_MATCH_1}:\n${ldd}")
    endif()
    message(STATUS "neither the build commands nor ldd of ${exe_name} name libcpp-httplib or libproj: ok")
  elseif(LIBRARIES STREQUAL "present")
    if(LDD AND (NOT ldd MATCHES "libcpp-httplib" OR NOT ldd MATCHES "libproj\\."))
      message(FATAL_ERROR "ldd ${exe_name} does not name both libcpp-httplib and libproj:\n${ldd}")
    endif()
    message(STATUS "ldd of ${exe_name} names libcpp-httplib and libproj: ok")
  else()
    message(FATAL_ERROR "installed_consumer.cmake: LIBRARIES is absent or present, not '${LIBRARIES}'")
  endif()
endif()
file(REMOVE_RECURSE "${WORK_DIR}")

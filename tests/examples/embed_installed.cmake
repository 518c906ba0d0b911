# Installs the current build into a temporary prefix, configures examples/embed against it with
# find_package(qaview), builds it and runs it — the way another robot project uses qaview.
# Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR, CXX, BUILD_TYPE, GENERATOR, SANITIZE, LAUNCHER.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR CXX GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "embed_installed.cmake: -D${v}=... is required")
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

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
if(NOT EXISTS "${prefix}/include/qaview/qaview.hpp")
  message(FATAL_ERROR "the install has no include/qaview/qaview.hpp")
endif()

set(args -S "${SOURCE_DIR}/examples/embed" -B "${WORK_DIR}/build" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_COMPILER=${CXX}")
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
run("configure examples/embed" ${CMAKE_COMMAND} ${args})
run("build examples/embed" ${CMAKE_COMMAND} --build "${WORK_DIR}/build")

file(GLOB exe "${WORK_DIR}/build/qaview-embed" "${WORK_DIR}/build/qaview-embed.exe")
if(NOT exe)
  message(FATAL_ERROR "examples/embed built no qaview-embed")
endif()
run("run qaview-embed" "${exe}")
message(STATUS "qaview-embed: ${last_output}")
if(NOT last_output MATCHES "room: 11\\.31 m2, 4524 cells" OR NOT last_output MATCHES "line robot: reached x = 3\\.00 m"
   OR NOT last_output MATCHES "closed loop: answered at x = [0-9.]+ m, y = 1\\.50 m")
  message(FATAL_ERROR "unexpected qaview-embed output: ${last_output}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")

# Helpers for the CMake scripts that run the built tools (cmake -P): include() this file.

# qaview_run(<expected exit code> <tool> <args>...): runs the tool and fails (FATAL_ERROR) on
# another exit code; sets `out` and `err` (its stdout and stderr) in the caller.
function(qaview_run expected tool)
  execute_process(COMMAND "${tool}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc STREQUAL "${expected}")
    message(FATAL_ERROR "${tool} ${ARGN}: exit code ${rc}, expected ${expected}\nstdout:\n${stdout}\nstderr:\n${stderr}")
  endif()
  set(out "${stdout}" PARENT_SCOPE)
  set(err "${stderr}" PARENT_SCOPE)
endfunction()

# expect_contains(<text> <substring>): fails unless text contains the substring.
function(expect_contains text what)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected to find '${what}' in:\n${text}")
  endif()
endfunction()

# expect_matches(<text> <regex>): fails unless text matches the regular expression.
function(expect_matches text regex)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "expected to match '${regex}':\n${text}")
  endif()
endfunction()

# png_size(<file> <out var>): "WIDTHxHEIGHT" of a PNG, from its IHDR chunk (bytes 16..23, big-endian).
function(png_size file out_var)
  file(READ "${file}" hex OFFSET 16 LIMIT 8 HEX)
  string(SUBSTRING "${hex}" 0 8 wh)
  string(SUBSTRING "${hex}" 8 8 hh)
  math(EXPR width "0x${wh}")
  math(EXPR height "0x${hh}")
  set(${out_var} "${width}x${height}" PARENT_SCOPE)
endfunction()

# Finds the dependencies of the parts being built, from the one list cmake/dependencies.txt (its
# Debian packages are what cmake/scripts/install-deps.sh installs). A missing one stops configure
# with the name of the package to install. The core's rows are always found; serve's only with
# QAVIEW_WITH_SERVE, imdf's only with QAVIEW_WITH_IMDF, the tools' and tests' only when built.
include_guard(GLOBAL)

# qaview_read_dependencies(<file>): reads the table into QAVIEW_DEPENDENCY_ROWS (row numbers) and
# QAVIEW_DEPENDENCY_<n>_{PART,DEBIAN,KIND,NAME,ARGUMENTS,CONSUMER} ('-' fields are empty;
# ARGUMENTS is a list). Also used by the installed package's generator (qaviewInstall.cmake).
function(qaview_read_dependencies file)
  file(STRINGS "${file}" lines REGEX "^[ \t]*[^# \t]")
  set(rows "")
  set(n 0)
  foreach(line IN LISTS lines)
    string(REPLACE "|" ";" fields "${line}")
    list(LENGTH fields count)
    if(NOT count EQUAL 6)
      message(FATAL_ERROR "${file}: a row needs 6 fields separated by '|': ${line}")
    endif()
    math(EXPR n "${n} + 1")
    list(APPEND rows ${n})
    foreach(column PART DEBIAN KIND NAME ARGUMENTS CONSUMER)
      list(POP_FRONT fields value)
      string(STRIP "${value}" value)
      if(value STREQUAL "-")
        set(value "")
      endif()
      if(column STREQUAL "ARGUMENTS")
        separate_arguments(value UNIX_COMMAND "${value}")
      endif()
      set(QAVIEW_DEPENDENCY_${n}_${column} "${value}" PARENT_SCOPE)
    endforeach()
  endforeach()
  set(QAVIEW_DEPENDENCY_ROWS ${rows} PARENT_SCOPE)
endfunction()

# qaview_require_dependencies(<part>...): finds every row of those parts, each a find_package or
# a pkg-config module as the imported target PkgConfig::<name>. A macro: what find_package sets
# stays visible, as when it is called at the top level.
macro(qaview_require_dependencies)
  set(_qaview_want_parts ${ARGN})
  foreach(_qaview_n IN LISTS QAVIEW_DEPENDENCY_ROWS)
    set(_qaview_name ${QAVIEW_DEPENDENCY_${_qaview_n}_NAME})
    set(_qaview_arguments ${QAVIEW_DEPENDENCY_${_qaview_n}_ARGUMENTS})
    set(_qaview_package "${QAVIEW_DEPENDENCY_${_qaview_n}_DEBIAN}")
    set(_qaview_part ${QAVIEW_DEPENDENCY_${_qaview_n}_PART})
    set(_qaview_kind "${QAVIEW_DEPENDENCY_${_qaview_n}_KIND}")
    if(NOT _qaview_part IN_LIST _qaview_want_parts OR NOT _qaview_kind)
      continue()
    endif()
    set(_qaview_hint "")
    if(_qaview_part STREQUAL "serve" OR _qaview_part STREQUAL "imdf")
      string(TOUPPER ${_qaview_part} _qaview_upper)
      set(_qaview_hint " (the ${_qaview_part} component; -DQAVIEW_WITH_${_qaview_upper}=OFF builds without it)")
    endif()
    if(_qaview_kind STREQUAL "cmake")
      find_package(${_qaview_name} ${_qaview_arguments} QUIET)
      if(NOT ${_qaview_name}_FOUND)
        message(FATAL_ERROR "qaview: dependency '${_qaview_name}' not found${_qaview_hint}. "
          "Install the Debian package '${_qaview_package}' (apt-get install ${_qaview_package}), "
          "or run cmake/scripts/install-deps.sh as root.")
      endif()
    elseif(_qaview_kind STREQUAL "pkg")
      find_package(PkgConfig QUIET)
      if(PKG_CONFIG_FOUND)
        pkg_check_modules(${_qaview_name} QUIET IMPORTED_TARGET GLOBAL ${_qaview_arguments})
      endif()
      if(NOT TARGET PkgConfig::${_qaview_name})
        message(FATAL_ERROR "qaview: dependency '${_qaview_arguments}' not found (through pkg-config)${_qaview_hint}. "
          "Install the Debian packages 'pkg-config ${_qaview_package}' (apt-get install pkg-config ${_qaview_package}), "
          "or run cmake/scripts/install-deps.sh as root.")
      endif()
    else()
      message(FATAL_ERROR "cmake/dependencies.txt: unknown kind '${_qaview_kind}' of '${_qaview_name}'")
    endif()
  endforeach()
endmacro()

qaview_read_dependencies(${CMAKE_CURRENT_LIST_DIR}/dependencies.txt)
set(_qaview_parts core)
foreach(_qaview_part_option serve=QAVIEW_WITH_SERVE imdf=QAVIEW_WITH_IMDF tools=QAVIEW_BUILD_TOOLS tests=QAVIEW_BUILD_TESTS)
  string(REPLACE "=" ";" _qaview_part_option "${_qaview_part_option}")
  list(GET _qaview_part_option 1 _qaview_option)
  if(${_qaview_option})
    list(GET _qaview_part_option 0 _qaview_part)
    list(APPEND _qaview_parts ${_qaview_part})
  endif()
endforeach()
qaview_require_dependencies(${_qaview_parts})

# WordNet 3.0 data (Debian wordnet-base): read at run time by the parser's WordNet step, not
# linked. Without it the step is off (QuestionParser::wordnet_status) and its tests are skipped.
if(NOT EXISTS /usr/share/wordnet/index.noun)
  message(STATUS "qaview: WordNet data not found in /usr/share/wordnet (Debian package wordnet-base): "
    "the parser's WordNet step will be off at run time and test_language_wordnet skipped")
endif()
# An allocator for the programs that measured faster with it (qaview_allocator; never the
# library, whose users choose their own): jemalloc (Debian libjemalloc-dev) when found, for
# bench_answering. Experiment I builds and frees a few million OctoMap nodes per scenario, and
# glibc's malloc spent about a fifth of its time consolidating them (10 scenarios: 123 s with
# glibc, 95 s with jemalloc). The closed loop's per-frame path measured 10-15 % slower with
# jemalloc (bench_execution: median 37-41 ms against 32-35 ms), so the tools, the tests and the
# other benchmarks keep glibc's. Not with the sanitizers or the fuzzers, which bring their own.
option(QAVIEW_JEMALLOC "Link bench_answering with jemalloc when it is found" ON)
if(NOT TARGET qaview_allocator)
  add_library(qaview_allocator INTERFACE)
  if(QAVIEW_JEMALLOC AND NOT QAVIEW_SANITIZE AND NOT QAVIEW_BUILD_FUZZERS)
    find_library(QAVIEW_JEMALLOC_LIBRARY NAMES jemalloc)
    if(QAVIEW_JEMALLOC_LIBRARY)
      # --no-as-needed: nothing names jemalloc's symbols, it replaces malloc by being loaded first.
      target_link_libraries(qaview_allocator INTERFACE -Wl,--push-state,--no-as-needed ${QAVIEW_JEMALLOC_LIBRARY}
                                                       -Wl,--pop-state)
      message(STATUS "qaview: bench_answering uses jemalloc (${QAVIEW_JEMALLOC_LIBRARY})")
    else()
      message(STATUS "qaview: jemalloc not found (Debian package libjemalloc-dev): bench_answering uses glibc's malloc")
    endif()
  endif()
endif()

# OctoMap ships variables, not an imported target: wrap them in one.
if(NOT TARGET qaview_octomap)
  add_library(qaview_octomap INTERFACE IMPORTED)
  set_target_properties(qaview_octomap PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")
endif()

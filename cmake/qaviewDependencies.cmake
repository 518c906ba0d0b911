# Finds every dependency from its Debian package. A missing one stops configure
# with the name of the package to install (cmake/scripts/install-deps.sh does it).
include_guard(GLOBAL)

macro(qaview_require name package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "qaview: dependency '${name}' not found. "
      "Install the Debian package '${package}' (apt-get install ${package}), "
      "or run cmake/scripts/install-deps.sh as root.")
  endif()
endmacro()

# qaview_require_pkg(<prefix> <pkg-config module> <Debian package>): a library found through
# pkg-config, as the imported target PkgConfig::<prefix>.
macro(qaview_require_pkg prefix module package)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(${prefix} QUIET IMPORTED_TARGET GLOBAL ${module})
  endif()
  if(NOT ${prefix}_FOUND)
    message(FATAL_ERROR "qaview: dependency '${module}' not found (through pkg-config). "
      "Install the Debian packages 'pkg-config ${package}' (apt-get install pkg-config ${package}), "
      "or run cmake/scripts/install-deps.sh as root.")
  endif()
endmacro()

qaview_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
qaview_require(octomap liboctomap-dev)
qaview_require(embree libembree-dev 3)
qaview_require(CGAL libcgal-dev)
qaview_require(Boost libboost-program-options-dev COMPONENTS program_options)
qaview_require(yaml-cpp libyaml-cpp-dev)
qaview_require(nlohmann_json nlohmann-json3-dev)
qaview_require(SQLite3 libsqlite3-dev)
qaview_require(PNG libpng-dev)
qaview_require(TBB libtbb-dev)
qaview_require(ICU libicu-dev COMPONENTS uc)  # language: NFC normalisation and case folding
qaview_require(Threads libc6-dev)
qaview_require(PROJ libproj-dev CONFIG)                     # world: IMDF import (WGS84 to a local plane)
qaview_require_pkg(GMPP GraphicsMagick++ libgraphicsmagick++1-dev)  # world: map images, as nav2 reads them
qaview_require_pkg(HTTPLIB cpp-httplib libcpp-httplib-dev)  # serve: the web server (src/serve only)
qaview_require(OpenSSL libssl-dev COMPONENTS Crypto)       # memory: SHA-256 names of stored images
# WordNet 3.0 data (Debian wordnet-base): read at run time by the parser's WordNet step, not
# linked. Without it the step is off (QuestionParser::wordnet_status) and its tests are skipped.
if(NOT EXISTS /usr/share/wordnet/index.noun)
  message(STATUS "qaview: WordNet data not found in /usr/share/wordnet (Debian package wordnet-base): "
    "the parser's WordNet step will be off at run time and test_language_wordnet skipped")
endif()
if(QAVIEW_BUILD_TESTS)
  qaview_require(Catch2 catch2)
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

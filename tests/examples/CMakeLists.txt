# Tests of the examples module.
qaview_add_test(test_examples_building test_building.cpp)

# Tests of the examples: the example building (test_building.cpp, linked with its generator) and
# the installed-package test (examples/embed built against `cmake --install` of this build).
qaview_link_example_building(test_examples_building)

# examples/embed against an installed copy. The sanitizer build passes its flags on, so the
# consumer links the sanitizer runtimes like the instrumented library.
add_test(NAME examples_embed_installed
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/embed-installed -DCXX=${CMAKE_CXX_COMPILER}
          -DBUILD_TYPE=$<CONFIG> -DGENERATOR=${CMAKE_GENERATOR} -DSANITIZE=${QAVIEW_SANITIZE}
          -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_installed.cmake)
set_tests_properties(examples_embed_installed PROPERTIES TIMEOUT 600)

# The README's main job on the example building (cmake/scripts/main-job.sh), outputs checked.
if(TARGET qaview-make-building AND TARGET qaview-info AND TARGET qaview-topomap AND TARGET qaview-parse AND TARGET qaview-score)
  add_test(NAME examples_main_job
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/main_job.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/main-job)
  # The whole main job (a generated floor, its prior, topological map, scores and a full drive)
  # repeats what the session, tool and hostile tests check piece by piece; the sanitizer run
  # (test.sh --sanitize) leaves it out by this label to keep CI within its time.
  set_tests_properties(examples_main_job PROPERTIES TIMEOUT 600 LABELS whole_job)
endif()

# Tests of the examples module.
qaview_add_test(test_examples_building test_building.cpp)

# Tests of the examples: the example building (test_building.cpp, linked with its generator) and
# the installed-package tests: consumer projects built against `cmake --install` of this build
# (installed_consumer.cmake). The sanitizer build passes its flags on, so the consumers link the
# sanitizer runtimes like the instrumented library. cmake/scripts/test.sh --static runs them on
# static builds, one of them core-only.
qaview_link_example_building(test_examples_building)

# qaview_add_installed_consumer_test(<name> <consumer> <libraries>): ctest <name> builds and runs
# examples/<consumer> against an installed copy (installed_consumer.cmake says what is checked).
function(qaview_add_installed_consumer_test name consumer libraries)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name} -DCXX=${CMAKE_CXX_COMPILER}
            -DBUILD_TYPE=$<CONFIG> -DGENERATOR=${CMAKE_GENERATOR} -DSANITIZE=${QAVIEW_SANITIZE}
            -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DCONSUMER=${consumer} -DLIBRARIES=${libraries}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_consumer.cmake)
  # One install of the build folder at a time (each writes its install_manifest.txt).
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 RESOURCE_LOCK qaview_install)
endfunction()
# examples/embed: the core only; its program loads neither cpp-httplib nor PROJ.
qaview_add_installed_consumer_test(examples_embed_installed embed absent)
# find_package(qaview REQUIRED COMPONENTS serve imdf): one symbol of each.
if(TARGET qaview::serve AND TARGET qaview::imdf)
  qaview_add_installed_consumer_test(examples_components_installed consumers/serve_imdf present)
endif()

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

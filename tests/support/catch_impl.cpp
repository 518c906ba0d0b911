// Catch2's implementation, without a main: compiled once for the whole suite (it is the slowest
// file to compile, 75 s under the sanitizers). The mains only call run_catch().
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "catch_run.hpp"

int qaview::test::run_catch(int argc, char** argv) {
  return Catch::Session().run(argc, argv);
}

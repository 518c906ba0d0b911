// Main of the unit tests (Catch2's implementation is catch_impl.cpp).
#include "catch_run.hpp"

int main(int argc, char** argv) {
  return qaview::test::run_catch(argc, argv);
}

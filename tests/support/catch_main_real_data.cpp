// Main of the tests on the real building data in ../shared/data/uw-cse. When that folder is
// absent (a user's fresh clone) every test case exits with 77, which ctest reports as skipped.
#include "catch_run.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "test_support.hpp"

int main(int argc, char** argv) {
  bool listing = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--list", 6) == 0) listing = true;
  }
  if (!listing && !qaview::test::shared_data_dir()) {
    std::fprintf(stderr, "SKIPPED: real-data test needs %s, which is absent\n",
                 qaview::test::expected_shared_data_dir().string().c_str());
    return 77;
  }
  return qaview::test::run_catch(argc, argv);
}

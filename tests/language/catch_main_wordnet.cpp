// Main of the tests that need the WordNet 3.0 data (Debian wordnet-base, /usr/share/wordnet).
// When it is absent every test case exits with 77, which ctest reports as skipped.
#include "catch_run.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>

int main(int argc, char** argv) {
  bool listing = false;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--list", 6) == 0) listing = true;
  const std::filesystem::path index = "/usr/share/wordnet/index.noun";
  if (!listing && !std::filesystem::is_regular_file(index)) {
    std::fprintf(stderr, "SKIPPED: needs the WordNet 3.0 data (%s, Debian package wordnet-base), which is absent\n",
                 index.string().c_str());
    return 77;
  }
  return qaview::test::run_catch(argc, argv);
}

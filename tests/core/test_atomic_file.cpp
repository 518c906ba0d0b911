// Atomic output: several files written together appear all at once or not at all.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "test_support.hpp"

using namespace qaview;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t files_in(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

}  // namespace

TEST_CASE("write_all_atomically writes every file, or none when one fails", "[core]") {
  test::TempDir dir;
  write_text_atomically(dir / "a.txt", "old a");
  auto text = [](std::string s) { return [s](const std::filesystem::path& tmp) { write_text_atomically(tmp, s); }; };
  write_all_atomically({{dir / "a.txt", text("new a")}, {dir / "b.txt", text("new b")}});
  CHECK(slurp(dir / "a.txt") == "new a");
  CHECK(slurp(dir / "b.txt") == "new b");
  CHECK(files_in(dir.path()) == 2);
  // The second write fails: the first file keeps its old contents and no temporary is left.
  CHECK_THROWS_AS(write_all_atomically(
                      {{dir / "a.txt", text("newer a")},
                       {dir / "c.txt", [](const std::filesystem::path&) { throw IoError("c.txt", "disk full"); }}}),
                  IoError);
  CHECK(slurp(dir / "a.txt") == "new a");
  CHECK_FALSE(std::filesystem::exists(dir / "c.txt"));
  CHECK(files_in(dir.path()) == 2);
  write_all_atomically({});  // nothing to do
}

// Outputs committed together or not at all, and the single-file atomic writes built on them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/output_set.hpp"
#include "test_support.hpp"

using namespace qaview;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST_CASE("OutputSet writes every output, and an empty path is an output not asked for") {
  const test::TempDir dir;
  OutputSet set;
  set.add(dir.path() / "a.txt", [](const fs::path& p) { write_text_file(p, "alpha"); });
  set.add({}, [](const fs::path&) { FAIL("an empty path must not be written"); });
  set.add(dir.path() / "b.txt", [](const fs::path& p) { write_text_file(p, "beta"); });
  CHECK(set.paths().size() == 2);
  set.commit();
  CHECK(slurp(dir.path() / "a.txt") == "alpha");
  CHECK(slurp(dir.path() / "b.txt") == "beta");
  CHECK(files_in(dir.path()) == 2);  // no temporaries left
}

TEST_CASE("OutputSet: a failing writer leaves no output and keeps the files that were there") {
  const test::TempDir dir;
  write_text_file(dir.path() / "a.txt", "old a");
  write_text_file(dir.path() / "a.txt.partial", "a user's file");
  OutputSet set;
  set.add(dir.path() / "a.txt", [](const fs::path& p) { write_text_file(p, "new a"); });
  set.add(dir.path() / "b.txt", [](const fs::path& p) { write_text_file(p, "new b"); });
  set.add(dir.path() / "c.txt", [](const fs::path&) { throw IoError("c.txt", "disk full"); });
  CHECK_THROWS_AS(set.commit(), IoError);
  CHECK(slurp(dir.path() / "a.txt") == "old a");
  CHECK_FALSE(fs::exists(dir.path() / "b.txt"));
  CHECK(slurp(dir.path() / "a.txt.partial") == "a user's file");
  CHECK(files_in(dir.path()) == 2);
}

TEST_CASE("OutputSet: a rename that fails puts back what the earlier renames replaced") {
  const test::TempDir dir;
  write_text_file(dir.path() / "a.txt", "old a");
  OutputSet set;
  set.add(dir.path() / "a.txt", [](const fs::path& p) { write_text_file(p, "new a"); });
  // The destination becomes a non-empty directory after the check (another program): the rename fails.
  set.add(dir.path() / "d", [&](const fs::path& p) {
    write_text_file(p, "file");
    fs::create_directory(dir.path() / "d");
    write_text_file(dir.path() / "d" / "inside", "x");
  });
  try {
    set.commit();
    FAIL("renaming onto a non-empty directory must fail");
  } catch (const IoError& e) {
    // The system's reason, not a stale errno ("Success").
    CHECK_THAT(e.what(), !Catch::Contains("Success"));
    CHECK_THAT(e.what(), Catch::Contains("cannot replace file"));
  }
  CHECK(slurp(dir.path() / "a.txt") == "old a");
  CHECK(fs::is_directory(dir.path() / "d"));
  CHECK(files_in(dir.path()) == 2);
}

TEST_CASE("OutputSet refuses, before writing, an output that is an input, another output or not a regular file") {
  const test::TempDir dir;
  const fs::path in = dir.path() / "in.yaml";
  write_text_file(in, "input");
  fs::create_directory(dir.path() / "folder");
  fs::create_symlink(in, dir.path() / "link.yaml");
  fs::create_symlink("/dev/null", dir.path() / "null.txt");
  bool wrote = false;
  const auto writer = [&](const fs::path& p) {
    wrote = true;
    write_text_file(p, "output");
  };
  const auto refused = [&](const fs::path& out, const std::string& why, const fs::path& other = {}) {
    OutputSet set;
    set.add_input(in);
    set.add(out, writer);
    if (!other.empty()) set.add(other, writer);
    try {
      set.commit();
      FAIL("accepted " + out.string());
    } catch (const Error& e) {
      CHECK_THAT(e.what(), Catch::Contains(out.string()) && Catch::Contains(why));
    }
  };
  refused(in, "is also an input");
  refused(dir.path() / "link.yaml", "is also an input");      // through a link
  refused(dir.path() / "." / "in.yaml", "is also an input");  // another spelling
  refused(dir.path() / "folder", "exists and is a directory");
  refused(dir.path() / "null.txt", "is a device (through a symbolic link)");
  refused(dir.path() / "missing" / "x.txt", "the folder");
  refused(dir.path() / "b.txt", "same file as the output", dir.path() / "folder" / ".." / "b.txt");
  CHECK_FALSE(wrote);
  CHECK(slurp(in) == "input");
  CHECK(files_in(dir.path()) == 4);
}

TEST_CASE("OutputSet checks the extensions a writer accepts, and writes through a link to a regular file") {
  const test::TempDir dir;
  OutputSet bad;
  bad.add(dir.path() / "a.txt", [](const fs::path&) { FAIL("must not be written"); }, {".bt", ".OT"});
  try {
    bad.check();
    FAIL("accepted .txt");
  } catch (const InvalidArgument& e) {
    CHECK_THAT(e.what(), Catch::Contains("extension must be .bt or .ot (got '.txt')"));
  }
  write_text_file(dir.path() / "target.ot", "old");
  fs::create_symlink(dir.path() / "target.ot", dir.path() / "link.ot");
  OutputSet set;
  set.add(dir.path() / "link.ot", [](const fs::path& p) { write_text_file(p, "new"); }, {".bt", ".ot"});
  set.commit();
  CHECK(fs::is_symlink(dir.path() / "link.ot"));
  CHECK(slurp(dir.path() / "target.ot") == "new");
  CHECK(files_in(dir.path()) == 2);
}

TEST_CASE("OutputSet refuses the same path twice") {
  OutputSet set;
  set.add("x.txt", [](const fs::path&) {});
  CHECK_THROWS_AS(set.add("x.txt", [](const fs::path&) {}), InvalidArgument);
}

TEST_CASE("write_text_atomically replaces a file whole, and a failed write keeps the old one") {
  const test::TempDir dir;
  const fs::path f = dir.path() / "f.txt";
  write_text_atomically(f, "one");
  write_text_atomically(f, "two");
  CHECK(slurp(f) == "two");
  CHECK_THROWS_AS(write_atomically(f, [](const fs::path&) { throw IoError("f", "boom"); }), IoError);
  CHECK(slurp(f) == "two");
  CHECK(files_in(dir.path()) == 1);
  CHECK_THROWS_AS(write_text_file(dir.path() / "missing" / "x.txt", "x"), IoError);
}

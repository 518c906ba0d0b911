// The hostile suite's image-memory cases (issue 27): the memory deletes only files it wrote in a
// folder it made (no symbolic link followed, no record's name trusted), reads only hash-named
// images whose content matches their name, never blocks on a FIFO, takes one writer lock per
// database whatever name it is opened by, reads a read-only copy without its `-shm`, and leaves
// no lock file behind when it refuses a file.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <future>
#include <thread>
#include <utility>

#include "core/detail/sqlite.hpp"
#include "qaview/core/error.hpp"
#include "qaview/memory/image_memory.hpp"
#include "qaview/render/image.hpp"
#include "test_support.hpp"

using namespace qaview;
using memory::ImageMemory;
using memory::Observation;
namespace fs = std::filesystem;

namespace {

const memory::MapIdentity kMap{std::string(64, 'a'), "test map"};

render::Image picture(int seed, int w = 16, int h = 12) {
  render::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.set(x, y,
              {static_cast<std::uint8_t>(x * 9 + seed), static_cast<std::uint8_t>(y * 3 + 5 * seed),
               static_cast<std::uint8_t>(seed * 13)});
  return img;
}

Observation at(int viewpoint, double time) {
  Observation o;
  o.viewpoint_id = viewpoint;
  o.place_id = viewpoint;
  o.time = time;
  o.source = "test";
  return o;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs SQL on a memory's database, as a tamperer would (the memory closed).
void tamper(const fs::path& db, const std::string& sql) {
  namespace sqlite = qaview::detail::sqlite;
  sqlite::Connection c(db.string(), {SQLITE_OPEN_READWRITE}, sqlite::classify(db.string()));
  c.exec(sql.c_str());
}

/// A valid PNG file of a picture the memory never stored.
void foreign_png(const fs::path& p, int seed) {
  const auto bytes = render::encode_png(picture(seed));
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// A memory at `path` with one record (picture 1 at viewpoint 1), closed again.
Observation one_image(const fs::path& path) {
  return ImageMemory::open_writer(path, kMap).record(at(1, memory::unix_now() - 5), picture(1));
}

/// Runs `f` (which may block reading the FIFO `fifo`) on a thread: its result and whether it came
/// within 2 s. When it did not, the FIFO gets a writer that closes at once (end of file), so that
/// the test ends either way.
std::pair<std::string, bool> within_2s_or_unblock(const std::function<std::string()>& f, const fs::path& fifo) {
  auto done = std::async(std::launch::async, f);
  const bool in_time = done.wait_for(std::chrono::seconds(2)) == std::future_status::ready;
  if (!in_time) {
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  return {done.get(), in_time};
}

}  // namespace

TEST_CASE("hostile memory: a new memory refuses an images folder it did not make and deletes nothing",
          "[hostile][memory]") {
  test::TempDir dir;
  const fs::path images = dir / "mem.images";
  fs::create_directories(images);
  const std::string hashlike = std::string(64, 'e') + ".png";
  write_text(images / hashlike, "a user's picture");
  write_text(images / "holiday.png", "another");
  CHECK_THROWS_AS(ImageMemory::open_writer(dir / "mem.sqlite", kMap), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_writer(dir / "mem.sqlite", kMap), Catch::Contains("mem.images"));
  CHECK(read_text(images / hashlike) == "a user's picture");
  CHECK(read_text(images / "holiday.png") == "another");
  CHECK_FALSE(fs::exists(dir / "mem.sqlite"));
  // An empty folder of that name is taken (nothing in it to lose).
  fs::remove(images / hashlike);
  fs::remove(images / "holiday.png");
  auto m = ImageMemory::open_writer(dir / "mem.sqlite", kMap);
  CHECK(m.record(at(1, memory::unix_now() - 5), picture(1)).id > 0);
}

TEST_CASE("hostile memory: an images folder that is a symbolic link is refused and its files stay",
          "[hostile][memory]") {
  test::TempDir dir;
  const fs::path path = dir / "mem.sqlite";
  { ImageMemory::open_writer(path, kMap).record(at(1, memory::unix_now() - 5), picture(1)); }
  const fs::path images = memory::images_dir_of(path);
  fs::rename(images, dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", images);
  const std::string victim = std::string(64, 'f') + ".png";
  write_text(dir / "elsewhere" / victim, "not the memory's");
  CHECK_THROWS_AS(ImageMemory::open_writer(path, kMap), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_writer(path, kMap), Catch::Contains("symbolic link"));
  CHECK(read_text(dir / "elsewhere" / victim) == "not the memory's");
  // A reader does not read through it either.
  const auto r = ImageMemory::open_reader(path, kMap.hash);
  CHECK_THROWS_AS(r.load_image(r.all().front()), IoError);
}

TEST_CASE("hostile memory: a record naming a file outside the folder gets nothing deleted and nothing read",
          "[hostile][memory]") {
  test::TempDir dir;
  const fs::path path = dir / "mem.sqlite";
  memory::MemoryOptions latest_only;
  latest_only.retention.keep_history = false;
  { ImageMemory::open_writer(path, kMap, latest_only).record(at(1, memory::unix_now() - 50), picture(1)); }
  foreign_png(dir / "victim.png", 7);
  const std::string victim_bytes = read_text(dir / "victim.png");
  for (const std::string& name : {(dir / "victim.png").string(), std::string("../victim.png")}) {
    INFO(name);
    tamper(path, "UPDATE observations SET image = '" + name + "'");
    {
      const auto r = ImageMemory::open_reader(path, kMap.hash);
      CHECK_THROWS_AS(r.load_image(r.all().front()), FormatError);
      CHECK_THROWS_WITH(r.load_image(r.all().front()), Catch::Contains("mem.sqlite") && Catch::Contains("image"));
      CHECK_THROWS_AS(r.image_path(r.all().front()), FormatError);
    }
    // The next record of the viewpoint releases the tampered one: its "file" is not removed.
    auto w = ImageMemory::open_writer(path, kMap, latest_only);
    CHECK(w.open_report().missing_images == 1);
    w.record(at(1, memory::unix_now() - 40), picture(2));
    CHECK(w.all().size() == 1);
    CHECK(read_text(dir / "victim.png") == victim_bytes);
  }
}

TEST_CASE("hostile memory: an image whose content does not match its name is refused", "[hostile][memory]") {
  test::TempDir dir;
  const fs::path path = dir / "mem.sqlite";
  const Observation o = one_image(path);
  const fs::path file = memory::images_dir_of(path) / o.image;
  foreign_png(file, 9);  // a valid PNG, of another picture
  const auto r = ImageMemory::open_reader(path, kMap.hash);
  CHECK_THROWS_AS(r.load_image(o), FormatError);
  CHECK_THROWS_WITH(r.load_image(o), Catch::Contains(o.image) && Catch::Contains("does not match"));
  // A writer storing that picture again mends the file instead of trusting it.
  auto w = ImageMemory::open_writer(path, kMap);
  const Observation again = w.record(at(2, memory::unix_now() - 4), picture(1));
  CHECK(again.image == o.image);
  CHECK(w.load_image(again).pixels() == picture(1).pixels());
}

TEST_CASE("hostile memory: a FIFO in the images folder is refused at once, never waited on", "[hostile][memory]") {
  test::TempDir dir;
  const fs::path path = dir / "mem.sqlite";
  const Observation o = one_image(path);
  const fs::path file = memory::images_dir_of(path) / o.image;
  fs::remove(file);
  REQUIRE(::mkfifo(file.c_str(), 0644) == 0);
  const auto r = ImageMemory::open_reader(path, kMap.hash);
  const auto [what, in_time] = within_2s_or_unblock(
      [&] {
        try {
          r.load_image(o);
          return std::string("loaded");
        } catch (const IoError& e) {
          return std::string(e.what());
        } catch (const std::exception& e) {
          return std::string("other: ") + e.what();
        }
      },
      file);
  CHECK(in_time);
  CHECK_THAT(what, Catch::Contains("not a regular file"));
  // The writer neither deletes nor trusts it: the FIFO is counted missing and left to the user...
  {
    auto w = ImageMemory::open_writer(path, kMap);
    CHECK(w.open_report().missing_images == 1);
  }
  // ...and a FIFO of a name no record holds is not an orphan the sweep may delete.
  const fs::path stray = memory::images_dir_of(path) / (std::string(64, '1') + ".png");
  REQUIRE(::mkfifo(stray.c_str(), 0644) == 0);
  { auto w = ImageMemory::open_writer(path, kMap); }
  CHECK(fs::is_fifo(fs::symlink_status(stray)));
  // A FIFO as the database is refused at once too.
  REQUIRE(::mkfifo((dir / "fifo.sqlite").c_str(), 0644) == 0);
  const auto [opened, opened_in_time] = within_2s_or_unblock(
      [&] {
        try {
          ImageMemory::open_reader(dir / "fifo.sqlite", "");
          return std::string("opened");
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
      },
      dir / "fifo.sqlite");
  CHECK_THAT(opened, Catch::Contains("fifo.sqlite"));
  CHECK(opened_in_time);
}

TEST_CASE("hostile memory: one writer per database whatever name opens it", "[hostile][memory]") {
  test::TempDir dir;
  const fs::path path = dir / "mem.sqlite";
  fs::create_directories(dir / "other");
  auto w = ImageMemory::open_writer(path, kMap);
  w.record(at(1, memory::unix_now() - 5), picture(1));
  fs::create_symlink(path, dir / "other" / "alias.sqlite");
  CHECK_THROWS_AS(ImageMemory::open_writer(dir / "other" / "alias.sqlite", kMap), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_writer(dir / "other" / "alias.sqlite", kMap), Catch::Contains("another process"));
  fs::create_hard_link(path, dir / "other" / "hard.sqlite");
  CHECK_THROWS_WITH(ImageMemory::open_writer(dir / "other" / "hard.sqlite", kMap), Catch::Contains("another process"));
  // A reader through the link finds the same images and M3D as the writer.
  const auto r = ImageMemory::open_reader(dir / "other" / "alias.sqlite", kMap.hash);
  CHECK(fs::equivalent(r.images_dir(), w.images_dir()));
  CHECK(r.m3d_path().parent_path() == w.m3d_path().parent_path());
  CHECK(r.m3d_path().filename() == w.m3d_path().filename());
  CHECK(r.load_image(r.all().front()).pixels() == picture(1).pixels());
}

TEST_CASE("hostile memory: a refused file leaves no lock file behind", "[hostile][memory]") {
  test::TempDir dir;
  write_text(dir / "junk.sqlite", "this is not a database at all, just some text.");
  CHECK_THROWS_AS(ImageMemory::open_writer(dir / "junk.sqlite", kMap), FormatError);
  CHECK_FALSE(fs::exists(dir / "junk.sqlite.lock"));
  { ImageMemory::open_writer(dir / "mem.sqlite", kMap); }
  const memory::MapIdentity other{std::string(64, 'b'), "other"};
  fs::remove(dir / "mem.sqlite.lock");
  CHECK_THROWS_AS(ImageMemory::open_writer(dir / "mem.sqlite", other), memory::ForeignMapError);
  CHECK_FALSE(fs::exists(dir / "mem.sqlite.lock"));
}

TEST_CASE("hostile memory: a read-only copy without its -shm file is read", "[hostile][memory]") {
  test::TempDir dir;
  const fs::path path = dir / "ro" / "mem.sqlite";
  fs::create_directories(dir / "ro");
  { ImageMemory::open_writer(path, kMap).record(at(1, memory::unix_now() - 5), picture(1)); }
  REQUIRE_FALSE(fs::exists(path.string() + "-shm"));
  // The folder read-only for the reader: a child that is not root (root ignores permissions).
  fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                  fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const pid_t child = ::fork();
  if (child == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) _exit(20);
    int code = 0;
    try {
      const auto r = ImageMemory::open_reader(path, kMap.hash);
      code = r.all().size() == 1 && r.load_image(r.all().front()).width() == 16 ? 0 : 10;
    } catch (...) {
      code = 11;
    }
    _exit(code);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  fs::permissions(dir / "ro", fs::perms::owner_all);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK_FALSE(fs::exists(path.string() + "-shm"));
}

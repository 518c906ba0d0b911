// The image memory: records and their images, the latest per viewpoint and the history with its
// retention, the map it is bound to, bad files, orphans, a second writer, readers during writes,
// failed writes.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <random>
#include <thread>

#include "memory/detail/sha256.hpp"
#include "qaview/core/error.hpp"
#include "qaview/memory/image_memory.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "test_support.hpp"

using namespace qaview;
using memory::ImageMemory;
using memory::Observation;

namespace {

const memory::MapIdentity kMap{std::string(64, 'a'), "test map"};

render::Image picture(int seed, int w = 32, int h = 24) {
  render::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.set(x, y,
              {static_cast<std::uint8_t>(x * 7 + seed), static_cast<std::uint8_t>(y * 5 + 3 * seed),
               static_cast<std::uint8_t>(seed * 11)});
  return img;
}

Observation at(int viewpoint, double time) {
  Observation o;
  o.viewpoint_id = viewpoint;
  o.place_id = viewpoint / 8;
  o.viewpoint_x = viewpoint * 0.5;
  o.viewpoint_y = 1.0;
  o.viewpoint_theta = 0.25 * viewpoint;
  o.pose = {o.viewpoint_x + 0.1, 1.05, o.viewpoint_theta};
  o.time = time;
  o.robot_stamp = time - 1000;
  o.source = "test";
  return o;
}

std::size_t png_files(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

}  // namespace

TEST_CASE("records keep their image, the latest per viewpoint and its history", "[memory]") {
  test::TempDir dir;
  const double t0 = memory::unix_now() - 3600;
  auto m = ImageMemory::open_writer(dir / "mem.sqlite", kMap);
  CHECK(m.open_report().created);
  const Observation a = m.record(at(3, t0), picture(1));
  const Observation b = m.record(at(3, t0 + 10), picture(2));
  const Observation c = m.record(at(5, t0 + 5), picture(3));
  CHECK(a.id < b.id);
  CHECK(b.id < c.id);
  CHECK(a.image != b.image);
  CHECK(a.image.size() == 64 + 4);
  const auto latest = m.latest();
  REQUIRE(latest.size() == 2);
  CHECK(latest[0].id == b.id);
  CHECK(latest[0].viewpoint_theta == Approx(0.75));
  CHECK(latest[0].pose.x == Approx(1.6));
  CHECK(latest[1].id == c.id);
  // As of a time between the two images of viewpoint 3: the first one; before all: nothing.
  const auto earlier = m.latest(t0 + 6);
  REQUIRE(earlier.size() == 2);
  CHECK(earlier[0].id == a.id);
  CHECK(m.latest(t0 - 1).empty());
  CHECK(m.history(3).size() == 2);
  // The image reads back pixel for pixel.
  const render::Image back = m.load_image(latest[1]);
  CHECK(back.pixels() == picture(3).pixels());
  // An identical image is stored once.
  const Observation d = m.record(at(7, t0 + 20), picture(3));
  CHECK(d.image == c.image);
  CHECK(m.stats().images == 3);
  CHECK(png_files(m.images_dir()) == 3);
}

TEST_CASE("the retention policy keeps the newest images per viewpoint and removes the others' files", "[memory]") {
  test::TempDir dir;
  const double t0 = memory::unix_now() - 3600;
  memory::MemoryOptions o;
  o.retention.per_viewpoint = 3;
  auto m = ImageMemory::open_writer(dir / "mem.sqlite", kMap, o);
  for (int k = 0; k < 6; ++k) m.record(at(1, t0 + k), picture(k));
  const auto h = m.history(1);
  REQUIRE(h.size() == 3);
  CHECK(h.front().time == Approx(t0 + 3));
  CHECK(h.back().time == Approx(t0 + 5));
  CHECK(png_files(m.images_dir()) == 3);

  SECTION("without history only the latest stays") {
    memory::MemoryOptions latest_only;
    latest_only.retention.keep_history = false;
    auto m2 = ImageMemory::open_writer(dir / "latest.sqlite", kMap, latest_only);
    for (int k = 0; k < 4; ++k) m2.record(at(2, t0 + k), picture(10 + k));
    CHECK(m2.history(2).size() == 1);
    CHECK(png_files(m2.images_dir()) == 1);
  }
  SECTION("images older than the age limit go, except each viewpoint's latest") {
    memory::MemoryOptions aged;
    aged.retention.max_age_s = 100;
    auto m3 = ImageMemory::open_writer(dir / "aged.sqlite", kMap, aged);
    m3.record(at(4, t0), picture(20));
    m3.record(at(4, t0 + 1), picture(21));
    m3.record(at(4, memory::unix_now() - 10), picture(22));
    const auto h4 = m3.history(4);
    REQUIRE(h4.size() == 1);
    CHECK(h4.front().time > t0 + 1000);
    m3.record(at(6, t0), picture(23));  // old, but the only one of viewpoint 6
    CHECK(m3.history(6).size() == 1);
  }
}

TEST_CASE("a memory of another map, a corrupt or foreign database are refused naming the file", "[memory]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  { ImageMemory::open_writer(path, kMap).record(at(1, memory::unix_now() - 5), picture(1)); }
  const memory::MapIdentity other{std::string(64, 'b'), "other"};
  CHECK_THROWS_AS(ImageMemory::open_writer(path, other), memory::ForeignMapError);
  CHECK_THROWS_WITH(ImageMemory::open_reader(path, other.hash),
                    Catch::Contains("mem.sqlite") && Catch::Contains("another map"));
  CHECK(ImageMemory::open_reader(path, "").map().hash == kMap.hash);

  std::ofstream(dir / "junk.sqlite") << "this is not a database at all, just some text.";
  CHECK_THROWS_AS(ImageMemory::open_writer(dir / "junk.sqlite", kMap), FormatError);
  CHECK_THROWS_WITH(ImageMemory::open_reader(dir / "junk.sqlite", ""), Catch::Contains("junk.sqlite"));

  // An SQLite database that is not a memory (a knowledge base) is not taken over.
  world::write_knowledge_base(world::KnowledgeBaseContents{}, dir / "kb.sqlite");
  CHECK_THROWS_WITH(ImageMemory::open_writer(dir / "kb.sqlite", kMap),
                    Catch::Contains("kb.sqlite") && Catch::Contains("not a qaview memory"));
  CHECK_THROWS_AS(ImageMemory::open_reader(dir / "kb.sqlite", ""), FormatError);
  std::ofstream(dir / "truncated.sqlite", std::ios::binary)
      << std::string("SQLite format 3\0", 16) << std::string(100, '\x07');
  CHECK_THROWS_AS(ImageMemory::open_reader(dir / "truncated.sqlite", ""), FormatError);
  CHECK_THROWS_AS(ImageMemory::open_reader(dir / "missing.sqlite", ""), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_reader(dir / "missing.sqlite", ""), Catch::Contains("missing.sqlite"));
}

TEST_CASE("orphan images and temporaries are swept when a writer opens, missing images are counted", "[memory]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  Observation kept;
  {
    auto m = ImageMemory::open_writer(path, kMap);
    kept = m.record(at(1, memory::unix_now() - 5), picture(1));
    m.record(at(2, memory::unix_now() - 4), picture(2));
  }
  const auto images = memory::images_dir_of(path);
  std::ofstream(images / (std::string(64, 'c') + ".png")) << "orphan";
  std::ofstream(images / (".tmp-" + std::string(64, 'd') + ".png-123")) << "half";
  {
    auto m = ImageMemory::open_writer(path, kMap);
    CHECK(m.open_report().orphans_removed == 1);
    CHECK(m.open_report().temporaries_removed == 1);
    CHECK(m.open_report().missing_images == 0);
    CHECK(png_files(images) == 2);
  }
  std::filesystem::remove(images / kept.image);
  auto m = ImageMemory::open_writer(path, kMap);
  CHECK(m.open_report().missing_images == 1);
  CHECK_THROWS_AS(m.load_image(m.latest().front()), IoError);
  CHECK_THROWS_WITH(m.load_image(m.latest().front()), Catch::Contains(kept.image));
}

TEST_CASE("one writer at a time, readers may not write, times in the future are refused", "[memory]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  auto w = ImageMemory::open_writer(path, kMap);
  CHECK_THROWS_AS(ImageMemory::open_writer(path, kMap), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_writer(path, kMap), Catch::Contains("mem.sqlite.lock"));
  auto r = ImageMemory::open_reader(path, kMap.hash);
  CHECK_THROWS_AS(r.record(at(1, memory::unix_now()), picture(1)), InvalidArgument);
  CHECK_THROWS_WITH(w.record(at(1, memory::unix_now() + 86400), picture(1)), Catch::Contains("future"));
  CHECK_THROWS_WITH(w.latest(memory::unix_now() + 86400), Catch::Contains("at"));
  CHECK_THROWS_AS(w.record(at(1, memory::unix_now()), render::Image()), InvalidArgument);
  CHECK(w.all().empty());
}

TEST_CASE("a reader sees every committed record while another thread writes", "[memory]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  memory::MemoryOptions fast;
  fast.sync_images = false;
  auto w = ImageMemory::open_writer(path, kMap, fast);
  const double t0 = memory::unix_now() - 1000;
  std::atomic<int> committed{0};
  std::thread writer([&] {
    for (int k = 0; k < 200; ++k) {
      w.record(at(k % 40, t0 + k), picture(k));
      committed.store(k + 1);
    }
  });
  auto r = ImageMemory::open_reader(path, kMap.hash);
  int reads = 0;
  bool ok = true;
  while (committed.load() < 200) {
    const int before = committed.load();
    const auto all = r.all();
    ok = ok && static_cast<int>(all.size()) >= before;
    for (const auto& o : r.latest()) ok = ok && std::filesystem::exists(r.image_path(o));
    ++reads;
  }
  writer.join();
  CHECK(ok);
  CHECK(reads > 0);
  CHECK(r.all().size() == 200);
  CHECK(r.latest().size() == 40);
}

namespace {

/// Records `image` in a child process whose files may not be written past 1 KiB (as on a full
/// disk): 0 when record() threw an IoError naming `names`, another code otherwise.
int record_with_full_disk(const std::filesystem::path& path, const render::Image& image, const std::string& names) {
  const pid_t child = fork();
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    int code = 0;
    try {
      auto m = ImageMemory::open_writer(path, kMap);
      rlimit lim{1024, 1024};  // smaller than a database page, larger than a 2 x 2 PNG
      setrlimit(RLIMIT_FSIZE, &lim);
      m.record(at(2, memory::unix_now() - 5), image);
      code = 10;  // it should have failed
    } catch (const IoError& e) {
      code = std::string(e.what()).find(names) != std::string::npos ? 0 : 11;
    } catch (...) {
      code = 12;
    }
    _exit(code);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

}  // namespace

TEST_CASE("a failed write is an error and the memory stays as it was", "[memory]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  { ImageMemory::open_writer(path, kMap).record(at(1, memory::unix_now() - 10), picture(1)); }
  std::mt19937 rng(3);
  render::Image noise(200, 150);  // incompressible: its PNG is larger than what may be written
  for (int y = 0; y < noise.height(); ++y)
    for (int x = 0; x < noise.width(); ++x)
      noise.set(x, y,
                {static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng())});
  SECTION("the image cannot be written") {
    CHECK(record_with_full_disk(path, noise, ".png") == 0);
  }
  SECTION("the record cannot be committed") {
    // A tiny image fits, then the database cannot grow: the error names the database.
    std::string database = path.filename().string();
    CHECK(record_with_full_disk(path, picture(5, 2, 2), database) == 0);
  }
  auto m = ImageMemory::open_writer(path, kMap);
  CHECK(m.all().size() == 1);
  CHECK(m.open_report().missing_images == 0);
  CHECK(png_files(m.images_dir()) == 1);
}

TEST_CASE("times are ISO 8601 or UNIX seconds", "[memory]") {
  CHECK(memory::iso8601(0) == "1970-01-01T00:00:00.000Z");
  CHECK(memory::iso8601(1797448200.25) == "2026-12-16T19:10:00.250Z");
  CHECK(memory::parse_time("2026-12-16T19:10:00.25Z") == Approx(1797448200.25));
  CHECK(memory::parse_time("2026-12-16T20:10:00+01:00") == Approx(1797448200));
  CHECK(memory::parse_time("2026-12-16 19:10") == Approx(1797448200));
  CHECK(memory::parse_time("1797448200.5") == Approx(1797448200.5));
  CHECK_THROWS_AS(memory::parse_time("yesterday", "at"), InvalidArgument);
  CHECK_THROWS_WITH(memory::parse_time("2026-13-01T00:00", "at"), Catch::Contains("at"));
}

TEST_CASE("a folder that cannot be written is an error naming it, and nothing is lost", "[memory]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  { ImageMemory::open_writer(path, kMap).record(at(1, memory::unix_now() - 10), picture(1)); }
  const auto images = memory::images_dir_of(path);
  // A memory whose parent is not a folder cannot be created.
  std::ofstream(dir / "file") << "x";
  CHECK_THROWS_AS(ImageMemory::open_writer(dir / "file" / "mem.sqlite", kMap), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_writer(dir / "file" / "mem.sqlite", kMap), Catch::Contains("file"));
  if (::geteuid() != 0) {
    // Read-only image folder (permissions do not stop root).
    std::filesystem::permissions(images, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    {
      auto m = ImageMemory::open_writer(path, kMap);
      CHECK_THROWS_AS(m.record(at(2, memory::unix_now() - 5), picture(2)), IoError);
    }
    std::filesystem::permissions(images, std::filesystem::perms::owner_all);
  }
  // The image folder replaced by a file: the writer cannot make it.
  std::filesystem::rename(images, dir / "images.saved");
  std::ofstream(images) << "not a folder";
  CHECK_THROWS_AS(ImageMemory::open_writer(path, kMap), IoError);
  CHECK_THROWS_WITH(ImageMemory::open_writer(path, kMap), Catch::Contains(images.string()));
  std::filesystem::remove(images);
  std::filesystem::rename(dir / "images.saved", images);
  const auto m = ImageMemory::open_reader(path, kMap.hash);
  REQUIRE(m.all().size() == 1);
  CHECK(std::filesystem::exists(m.image_path(m.all().front())));
}

TEST_CASE("the latest records now equal the latest as of now, through retention and out-of-order times", "[memory]") {
  test::TempDir dir;
  memory::MemoryOptions o;
  o.retention.per_viewpoint = 2;
  auto m = ImageMemory::open_writer(dir / "mem.sqlite", kMap, o);
  const double t0 = memory::unix_now() - 1000;
  std::mt19937 rng(5);
  for (int k = 0; k < 60; ++k)  // times out of order, some equal
    m.record(at(k % 7, t0 + static_cast<double>(rng() % 40)), picture(k % 11));
  const auto ids = [](const std::vector<Observation>& v) {
    std::vector<std::int64_t> out;
    for (const auto& x : v) out.push_back(x.viewpoint_id * 100000 + static_cast<std::int64_t>(x.time));
    return out;
  };
  const auto now = m.latest();
  CHECK(now.size() == 7);
  CHECK(ids(now) == ids(m.latest(memory::unix_now())));
  // A reader of the same memory, and a writer reopening it, agree.
  CHECK(ids(ImageMemory::open_reader(dir / "mem.sqlite", kMap.hash).latest()) == ids(now));
}

TEST_CASE("images and maps are named by SHA-256 (FIPS 180-4 test vectors)", "[memory]") {
  const auto digest = [](const std::string& text, std::size_t pieces) {
    memory::detail::Sha256 sha;
    const std::size_t step = text.size() / pieces + 1;
    for (std::size_t i = 0; i < text.size(); i += step) sha.update(text.data() + i, std::min(step, text.size() - i));
    return sha.hex();
  };
  CHECK(digest("", 1) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(digest("abc", 1) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string two_blocks = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  CHECK(digest(two_blocks, 1) == "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(digest(two_blocks, 7) == digest(two_blocks, 1));  // incremental updates agree
}

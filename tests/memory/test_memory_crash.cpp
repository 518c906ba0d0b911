// Crash safety, tested: a recorder process killed with SIGKILL at random moments, many times,
// leaves a memory that opens, holds every record that committed (the child reports each id once
// record() returned) and names no missing image, with and without fsync of the images; the next
// writer sweeps what the kill left.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "qaview/memory/image_memory.hpp"
#include "test_support.hpp"

using namespace qaview;
using memory::ImageMemory;

namespace {

const memory::MapIdentity kMap{std::string(64, 'e'), "crash test map"};
constexpr int kViewpoints = 12;

/// The child: records images as fast as it can, reporting "viewpoint id" pairs after each commit.
[[noreturn]] void record_forever(const std::filesystem::path& path, int round, int per_viewpoint, int out) {
  int code = 0;
  try {
    memory::MemoryOptions o;
    o.retention.per_viewpoint = per_viewpoint;
    o.sync_images = round % 4 < 2;  // without fsync too: a killed process loses nothing written
    auto m = ImageMemory::open_writer(path, kMap, o);
    const double t0 = memory::unix_now() - 3e5 + round * 1e4;  // within the 7-day age limit
    for (int k = 0;; ++k) {
      render::Image img(64 + k % 7, 48);
      for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
          img.set(x, y,
                  {static_cast<std::uint8_t>(x + round), static_cast<std::uint8_t>(y + k),
                   static_cast<std::uint8_t>(k * 13 + x * y)});
      memory::Observation ob;
      ob.viewpoint_id = k % kViewpoints;
      ob.time = t0 + k;
      ob.source = "crash";
      const auto rec = m.record(ob, img);
      const std::int64_t msg[2] = {ob.viewpoint_id, rec.id};
      if (write(out, msg, sizeof msg) != static_cast<ssize_t>(sizeof msg)) _exit(3);
    }
  } catch (...) {
    code = 2;
  }
  _exit(code);
}

}  // namespace

TEST_CASE("a recorder killed with SIGKILL at random moments loses no committed record", "[memory][crash]") {
  test::TempDir dir;
  const auto path = dir / "mem.sqlite";
  std::mt19937 rng(12);
  std::map<int, std::vector<std::int64_t>> committed;  // per viewpoint, in commit order
  std::size_t kills = 0, total = 0;
  for (int round = 0; round < 20; ++round) {
    const int per_viewpoint = round % 2 == 0 ? 1000 : 3;  // odd rounds also delete old records
    int fds[2];
    REQUIRE(pipe(fds) == 0);
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      close(fds[0]);
      record_forever(path, round, per_viewpoint, fds[1]);
    }
    close(fds[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(30, 250)(rng)));
    REQUIRE(kill(child, SIGKILL) == 0);
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    CHECK(WIFSIGNALED(status));  // it was recording, not failing
    kills += WIFSIGNALED(status) ? 1 : 0;
    std::int64_t msg[2];
    while (read(fds[0], msg, sizeof msg) == static_cast<ssize_t>(sizeof msg)) {
      committed[static_cast<int>(msg[0])].push_back(msg[1]);
      ++total;
    }
    close(fds[0]);

    if (!std::filesystem::exists(path)) {
      // Killed while creating the memory: it does not exist at all, and nothing was committed.
      CHECK(total == 0);
      continue;
    }
    // A reader (which mends nothing) finds every committed record the policy keeps, and every
    // record's image.
    const auto m = ImageMemory::open_reader(path, kMap.hash);
    std::set<std::int64_t> present;
    bool images_ok = true;
    for (const auto& o : m.all()) {
      present.insert(o.id);
      images_ok = images_ok && std::filesystem::exists(m.image_path(o));
    }
    CHECK(images_ok);
    // A committed record may only be gone when the retention policy removed it: then three newer
    // records of its viewpoint are there (a record may also commit just before the kill without
    // being reported, so the newest ones need not all be reported).
    std::map<int, std::vector<std::int64_t>> by_viewpoint;
    for (const auto& o : m.all()) by_viewpoint[o.viewpoint_id].push_back(o.id);
    bool all_kept = true;
    for (const auto& [v, ids] : committed)
      for (const auto id : ids) {
        if (present.count(id)) continue;
        const auto& now = by_viewpoint[v];
        const auto newer = std::count_if(now.begin(), now.end(), [&](std::int64_t k) { return k > id; });
        if (newer < 3) {
          all_kept = false;
          UNSCOPED_INFO("round " << round << ": viewpoint " << v << ": committed record " << id
                                 << " is missing with only " << newer << " newer ones");
        }
      }
    CHECK(all_kept);
    if (round == 0) {
      for (const auto& [v, ids] : committed)
        for (const auto id : ids) CHECK(present.count(id) == 1);
    }
  }
  CHECK(kills == 20);
  CHECK(total > 20);  // the kills hit a recorder that was committing
  // The next writer opens, sweeps what the kills left half-done, and every image is there.
  auto m = ImageMemory::open_writer(path, kMap);
  CHECK(m.open_report().missing_images == 0);
  std::set<std::string> named;
  for (const auto& o : m.all()) named.insert(o.image);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(m.images_dir())) {
    if (e.path().filename() == ".qaview-memory") continue;  // the folder's marker
    ++files;
    CHECK(named.count(e.path().filename().string()) == 1);
  }
  CHECK(files == named.size());
}

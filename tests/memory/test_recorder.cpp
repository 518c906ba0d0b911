// The recorder: a viewpoint is visited when the robot passes within the position and yaw
// tolerances; it is recorded once per pass (a robot standing still records once), again after
// the robot left; at most one viewpoint per place; a camera that fails is counted, not thrown.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "qaview/core/error.hpp"
#include "qaview/memory/recorder.hpp"
#include "test_support.hpp"

using namespace qaview;

namespace {

const memory::MapIdentity kMap{std::string(64, 'r'), "recorder test map"};

/// A camera that returns a small picture (its pixels count the captures) or fails on demand.
class FakeCamera final : public execution::Camera {
public:
  bool fail = false;
  int captures = 0;
  execution::CameraImage capture() override {
    if (fail) throw Error("the fake camera failed");
    ++captures;
    execution::CameraImage c;
    c.image = render::Image(8, 6, {static_cast<std::uint8_t>(captures), 10, 20});
    c.stamp = captures;
    return c;
  }
};

}  // namespace

TEST_CASE("a viewpoint is recorded once per pass within the position and yaw tolerances", "[memory][recorder]") {
  test::TempDir dir;
  auto mem = memory::ImageMemory::open_writer(dir / "mem.sqlite", kMap);
  FakeCamera camera;
  // Place 0 at (1, 1) looking east (id 0) and north (id 1); place 1 at (3, 1) looking east (id 2).
  const double half_pi = std::numbers::pi / 2;
  std::vector<topology::Viewpoint> vps{{0, 0, 1.0, 1.0, 0.0}, {1, 0, 1.0, 1.0, half_pi}, {2, 1, 3.0, 1.0, 0.0}};
  memory::RecorderOptions o;  // 22.5°, leave at 1.5 ×
  o.position_tolerance_m = 0.25;
  const double t0 = memory::unix_now() - 3600;  // within the retention's age limit
  memory::Recorder rec(mem, vps, camera, o, [t0](double stamp) { return t0 + stamp; });

  CHECK(rec.observe({0.7, 1.0, 0.0}, 0).empty());  // 0.3 m away: not yet
  auto got = rec.observe({0.9, 1.02, 0.1}, 1);     // inside, yaw 5.7°: the east-looking one
  REQUIRE(got.size() == 1);
  CHECK(got[0].viewpoint_id == 0);
  CHECK(got[0].place_id == 0);
  CHECK(got[0].viewpoint_theta == 0.0);
  CHECK(got[0].pose.x == Approx(0.9));
  CHECK(got[0].time == Approx(t0 + 1));  // the camera's stamp through the time mapping
  CHECK(got[0].source == "task");
  CHECK(rec.observe({1.0, 1.0, 0.05}, 2).empty());  // still inside: not again
  CHECK(rec.observe({1.3, 1.0, 0.0}, 3).empty());   // 0.3 m: outside but not left (< 0.375 m)
  CHECK(rec.observe({1.1, 1.0, 0.0}, 4).empty());   // back inside without having left
  CHECK(rec.observe({1.5, 1.0, 0.0}, 5).empty());   // left
  got = rec.observe({1.1, 1.0, 0.0}, 6);
  REQUIRE(got.size() == 1);  // a second pass
  CHECK(got[0].viewpoint_id == 0);
  // Turning on the spot: 57° from both yaws is neither; 80° is the north-looking one.
  CHECK(rec.observe({1.0, 1.0, 1.0}, 7).empty());
  got = rec.observe({1.0, 1.0, 1.4}, 8);
  REQUIRE(got.size() == 1);
  CHECK(got[0].viewpoint_id == 1);
  // Driving on east to place 1.
  CHECK(rec.observe({2.0, 1.0, 0.0}, 9).empty());
  got = rec.observe({2.8, 1.0, 0.0}, 10);
  REQUIRE(got.size() == 1);
  CHECK(got[0].viewpoint_id == 2);
  CHECK(rec.stats().visits == 4);
  CHECK(rec.stats().recorded == 4);
  CHECK(rec.stats().record_s.size() == 4);
  CHECK(camera.captures == 4);
  CHECK(mem.all().size() == 4);
  CHECK(mem.latest().size() == 3);
  // The path driven: a pose every 0.25 m or 30° of turning, written before each image.
  const auto before = mem.track().size();
  CHECK(before >= 4);
  rec.flush_track();
  const auto track = mem.track();
  CHECK(track.size() >= before);
  CHECK(track.front().pose.x == Approx(0.7));
  CHECK(track.back().pose.x == Approx(2.8));
  for (std::size_t i = 1; i < track.size(); ++i) CHECK(track[i].time >= track[i - 1].time);
  CHECK(mem.track(t0 + 1.5).size() < track.size());  // as of a time
}

TEST_CASE("a failing camera is counted by the recorder, never thrown", "[memory][recorder]") {
  test::TempDir dir;
  auto mem = memory::ImageMemory::open_writer(dir / "mem.sqlite", kMap);
  FakeCamera camera;
  camera.fail = true;
  memory::Recorder rec(mem, {{0, 0, 1.0, 1.0, 0.0}}, camera);
  CHECK(rec.observe({1.0, 1.0, 0.0}, 0).empty());
  CHECK(rec.stats().visits == 1);
  CHECK(rec.stats().recorded == 0);
  CHECK(rec.stats().failures == 1);
  CHECK_THAT(rec.stats().last_error, Catch::Contains("fake camera failed"));
  CHECK(mem.all().empty());
}

TEST_CASE("a recorder refuses a read-only memory and invalid tolerances", "[memory][recorder]") {
  test::TempDir dir;
  { auto w = memory::ImageMemory::open_writer(dir / "mem.sqlite", kMap); }
  auto reader = memory::ImageMemory::open_reader(dir / "mem.sqlite", kMap.hash);
  FakeCamera camera;
  CHECK_THROWS_AS(memory::Recorder(reader, {}, camera), InvalidArgument);
  auto writer = memory::ImageMemory::open_writer(dir / "mem.sqlite", kMap);
  memory::RecorderOptions o;
  o.yaw_tolerance_deg = 0;
  CHECK_THROWS_WITH(memory::Recorder(writer, {}, camera, o), Catch::Contains("yaw_tolerance_deg"));
  o = {};
  o.leave_factor = 0.5;
  CHECK_THROWS_WITH(memory::Recorder(writer, {}, camera, o), Catch::Contains("leave_factor"));
}

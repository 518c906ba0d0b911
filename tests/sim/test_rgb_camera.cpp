// The colour camera: a person in full view covers the pixels worked out from the geometry and
// none behind a closed door (which then shows instead); labels and colours agree; an unlabelled
// world renders in greys; the same pose gives the same image.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "qaview/core/error.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "sim_scenes.hpp"

using namespace qaview;

namespace {

/// A corridor-side wall at x = 3 with a 1 m doorway (y 1.5 .. 2.5), a person 1.5 m behind it in
/// the room, and optionally the door closed; the camera at (0.5, 2.0) faces the doorway.
test::SimScene doorway_scene(bool closed) {
  test::SimScene s(8, 4);
  s.floor();
  s.wall(3.0, 0.0, 3.1, 1.5);
  s.wall(3.0, 2.5, 3.1, 4.0);
  s.wall(7.0, 0.0, 7.1, 4.0);
  s.add({4.4, 1.8, 0.0}, {4.8, 2.2, 1.7}, "Michael Chung", "person", false);
  if (closed) s.add({3.05, 1.5, 0.0}, {3.1, 2.5, 2.0}, "door_room", "door", false);
  return s;
}

const execution::Pose2D kPose{0.5, 2.0, 0.0};

/// Pixels that show nothing.
std::size_t counts_nothing(const sim::RgbFrame& f) {
  return static_cast<std::size_t>(std::count(f.depth_m.begin(), f.depth_m.end(), 0.0f));
}

}  // namespace

TEST_CASE("rgb camera: a person in view covers their pixels, behind a closed door none", "[sim]") {
  const auto open_truth = doorway_scene(false).truth(), closed_truth = doorway_scene(true).truth();
  const sim::RgbCamera open_cam(*open_truth), closed_cam(*closed_truth);
  const auto open = open_cam.render(kPose, 3.0), closed = closed_cam.render(kPose, 3.0);
  const auto person = *open_truth->labels().find_instance("Michael Chung");
  const auto door = *closed_truth->labels().find_instance("door_room");
  REQUIRE(open.camera.image.width() == 640);
  REQUIRE(open.camera.image.height() == 480);
  CHECK(open.camera.stamp == 3.0);
  // By hand: the person's front face x = 4.4 is 3.9 m ahead, 0.4 m wide and 1.7 m tall from the
  // floor: about fx · 0.4 / 3.9 columns by fy · 1.7 / 3.9 rows (fully inside the doorway's view).
  const auto& k = open.intrinsics;
  const double expected = (k.fx * 0.4 / 3.9) * (k.fy * 1.7 / 3.9);
  const auto seen = static_cast<double>(open.labels.count(person));
  CHECK(seen == Approx(expected).epsilon(0.08));
  CHECK(open.labels.count(door) == 0);
  CHECK(closed.labels.count(person) == 0);
  CHECK(closed.labels.count(*closed_truth->labels().find_instance("door_room")) > 10000);
  // Classes match instances; the person's pixels are coloured as a person, not as the wall.
  const auto wall_colour = sim::class_colour("wall");
  int red_shirt_or_trousers = 0;
  for (std::size_t i = 0; i < open.labels.instance.size(); ++i) {
    const auto id = open.labels.instance[i];
    CHECK(open.labels.class_id[i] == open_truth->labels().instances()[id].class_id);
    if (id != person) continue;
    const auto c = open.camera.image.pixels()[i];
    CHECK(!(c == wall_colour));
    red_shirt_or_trousers += c.r != c.g;  // shirts, trousers and skin are coloured, walls near grey
  }
  CHECK(red_shirt_or_trousers == static_cast<int>(seen));
  // Depth per pixel: the person's face 3.9 m ahead; the voxel each pixel shows carries its label.
  std::size_t keyed = 0;
  for (std::size_t i = 0; i < open.labels.instance.size(); ++i) {
    if (open.labels.instance[i] == person && open.depth_m[i] < 3.95f)
      CHECK(open.depth_m[i] == Approx(3.9).margin(1e-4));
    if (open.depth_m[i] > 0) keyed += open_truth->instance_at(open.voxels[i]) == open.labels.instance[i];
  }
  CHECK(keyed == open.labels.instance.size() - counts_nothing(open));
  // The floor is visible in the lower half, nothing above the walls.
  const auto counts = open.labels.counts();
  CHECK(counts.at(*open_truth->labels().find_instance("floor")) > 30000);
  CHECK(counts.at(0) > 10000);
  CHECK(open.camera.image.at(320, 0) == open_cam.options().background);
}

TEST_CASE("rgb camera: deterministic, and an unlabelled world renders in greys", "[sim]") {
  const auto s = doorway_scene(false);
  const auto truth = s.truth(/*with_labels=*/false);
  const sim::RgbCamera cam(*truth);
  const auto a = cam.render(kPose), b = cam.render(kPose);
  CHECK(a.camera.image.pixels() == b.camera.image.pixels());
  std::size_t hits = 0;
  for (std::size_t i = 0; i < a.labels.instance.size(); ++i) {
    CHECK(a.labels.instance[i] == 0);
    if (a.depth_m[i] > 0) {
      ++hits;
      const auto c = a.camera.image.pixels()[i];
      CHECK((c.r == c.g && c.g == c.b));
    }
  }
  CHECK(hits > 100000);
  sim::RgbCameraOptions bad;
  bad.hfov_deg = 180;
  CHECK_THROWS_AS(sim::RgbCamera(*truth, bad), InvalidArgument);
  const auto manifest = sim::RgbCameraOptions::from_camera(world::CameraParameters{});
  CHECK(manifest.hfov_deg == 97.0);
  CHECK(manifest.height_m == 1.31);
  CHECK(sim::class_colour("no_such_class") == sim::class_colour("no_such_class"));
}

// RayCaster: Embree and OctoMap castRay against analytic scenes (closed room, wall with a
// window sill at 0.85 m, door open/closed), hand-computed hits and bad input.
#include <catch2/catch.hpp>

#include <numbers>
#include <random>

#include "qaview/core/error.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "scenes.hpp"

using namespace qaview;
using Eigen::Vector3d;
using visibility::Ray;
using visibility::RayHit;

namespace {

constexpr double kRange = 15.0;

octomap::OcTreeKey key_at(double res, double x, double y, double z) {
  auto k = [res](double v) { return static_cast<octomap::key_type>(static_cast<int>(std::floor(v / res)) + 32768); };
  return octomap::OcTreeKey(k(x), k(y), k(z));
}

// A closed room: interior [0, 4] × [0, 3] × [0, 2.5] m, walls 0.2 m thick.
test::Scene closed_room() {
  test::Scene s;
  s.add({-0.2, -0.2, -0.2}, {4.2, 3.2, 0.0});  // floor
  s.add({-0.2, -0.2, 2.5}, {4.2, 3.2, 2.7});   // ceiling
  s.add({-0.2, -0.2, 0.0}, {0.0, 3.2, 2.5});   // west
  s.add({4.0, -0.2, 0.0}, {4.2, 3.2, 2.5});    // east
  s.add({0.0, -0.2, 0.0}, {4.0, 0.0, 2.5});    // south
  s.add({0.0, 3.0, 0.0}, {4.0, 3.2, 2.5});     // north
  return s;
}

// Rays of a camera grid and a casters' agreement with the analytic first hit.
void check_against_analytic(const test::Scene& scene, const std::vector<Ray>& rays, double range = kRange) {
  const auto tree = scene.tree();
  visibility::OctomapRayCaster octo(tree);
  visibility::EmbreeRayCaster embree(tree);
  std::vector<RayHit> a(rays.size()), b(rays.size());
  octo.cast(rays, range, a);
  embree.cast(rays, range, b);
  std::size_t compared = 0, hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    bool tie = false;
    const auto expected = scene.first_hit(rays[i], range, &tie);
    if (tie) continue;
    ++compared;
    hits += expected.has_value();
    INFO("ray " << i << " dir " << rays[i].direction.transpose());
    CHECK(test::same(a[i], expected));
    CHECK(test::same(b[i], expected));
  }
  CHECK(compared > rays.size() * 9 / 10);
  CHECK(hits > 0);
}

std::vector<Ray> camera_rays(double x, double y, double theta, world::CameraParameters cam = {}) {
  std::vector<Ray> rays;
  visibility::CameraRayGrid(cam).rays(x, y, theta, rays);
  return rays;
}

}  // namespace

TEST_CASE("closed box room: every ray hits a wall, as computed analytically") {
  const auto scene = closed_room();
  for (double theta : {0.0, 0.7, 2.0, -2.5}) check_against_analytic(scene, camera_rays(1.537, 1.291, theta));
  // Hand-computed: straight ahead from (1.537, 1.291, 1.31) along +x hits the east wall's first
  // voxel layer x in [4.0, 4.1); straight up hits the ceiling's lowest layer.
  const auto tree = scene.tree();
  visibility::EmbreeRayCaster embree(tree);
  const std::vector<Ray> rays = {
      {{1.537, 1.291, 1.31}, {1, 0, 0}}, {{1.537, 1.291, 1.31}, {0, 0, 1}}, {{1.537, 1.291, 1.31}, {-1, 0, 0}}};
  std::vector<RayHit> hits(rays.size());
  embree.cast(rays, kRange, hits);
  CHECK(hits[0].hit);
  CHECK(hits[0].key == key_at(0.1, 4.05, 1.25, 1.35));
  CHECK(hits[1].key == key_at(0.1, 1.55, 1.25, 2.55));
  CHECK(hits[2].key == key_at(0.1, -0.05, 1.25, 1.35));
  // A closed room: no ray escapes.
  const auto all = camera_rays(1.537, 1.291, 0.3);
  std::vector<RayHit> h(all.size());
  embree.cast(all, kRange, h);
  for (const auto& x : h) CHECK(x.hit);
}

TEST_CASE("wall with a window sill at 0.85 m: low rays stop at the sill, others reach the back wall") {
  test::Scene s;
  s.add({2.0, -3.0, 0.0}, {2.1, 3.0, 0.85});  // wall below the window: top at 0.85 m... (voxel grid 0.05)
  s.res = 0.05;
  s.add({4.0, -3.0, 0.0}, {4.1, 3.0, 2.5});  // back wall
  check_against_analytic(s, camera_rays(0.013, 0.021, 0.0, [] {
                           world::CameraParameters c;
                           return c;
                         }()));
  const auto tree = s.tree();
  visibility::EmbreeRayCaster embree(tree);
  visibility::OctomapRayCaster octo(tree);
  const Vector3d o(0.013, 0.021, 1.31);
  // Pitch −30°: z at x = 2.0 is 1.31 − 1.987·tan 30° = 0.163 < 0.85 → the sill wall.
  // Pitch −10°: z at x = 2.0 is 0.96 > 0.85 → passes over; at x = 4.0, z = 0.783 → back wall.
  const double p30 = -30 * std::numbers::pi / 180, p10 = -10 * std::numbers::pi / 180;
  const std::vector<Ray> rays = {{o, visibility::direction_of(0, p30)}, {o, visibility::direction_of(0, p10)}};
  std::vector<RayHit> a(2), b(2);
  embree.cast(rays, kRange, a);
  octo.cast(rays, kRange, b);
  const double z30 = 1.31 + (2.0 - o.x()) * std::tan(p30), z10 = 1.31 + (4.0 - o.x()) * std::tan(p10);
  const double y30 = o.y(), y10 = o.y();
  CHECK(a[0].key == key_at(0.05, 2.025, y30, z30));
  CHECK(a[1].key == key_at(0.05, 4.025, y10, z10));
  CHECK(b[0].key == a[0].key);
  CHECK(b[1].key == a[1].key);
}

TEST_CASE("door open and closed: the room behind is visible only through the open door") {
  auto make = [](bool closed) {
    test::Scene s;
    s.add({2.0, -3.0, 0.0}, {2.1, -0.5, 2.5});  // wall left of the door
    s.add({2.0, 0.5, 0.0}, {2.1, 3.0, 2.5});    // wall right of the door
    s.add({2.0, -0.5, 2.0}, {2.1, 0.5, 2.5});   // lintel above the 2.0 m door
    if (closed) s.add({2.0, -0.5, 0.0}, {2.1, 0.5, 2.0});
    s.add({4.0, -3.0, 0.0}, {4.1, 3.0, 2.5});  // back wall of the room behind
    return s;
  };
  const auto rays = camera_rays(0.013, 0.021, 0.0);
  for (bool closed : {false, true}) {
    const auto scene = make(closed);
    check_against_analytic(scene, rays);
    const auto tree = scene.tree();
    visibility::EmbreeRayCaster embree(tree);
    std::vector<RayHit> h(rays.size());
    embree.cast(rays, kRange, h);
    std::size_t behind = 0;
    const auto x_back = key_at(0.1, 4.05, 0, 0)[0];
    for (const auto& x : h) behind += x.hit && x.key[0] == x_back;
    if (closed) {
      CHECK(behind == 0);
    } else {
      // Hand count: through the 1.0 m × 2.0 m opening at 2 m, the back wall at 4 m shows a
      // 2.0 m × 3.9 m (vertical clipped by the FOV) window: rays inside it must be > 0.
      CHECK(behind > 100);
    }
  }
}

TEST_CASE("range: a voxel whose centre lies beyond the range is not hit") {
  test::Scene s;
  s.add({5.0, -1.0, 0.0}, {5.1, 1.0, 2.0});
  const auto tree = s.tree();
  visibility::EmbreeRayCaster embree(tree);
  visibility::OctomapRayCaster octo(tree);
  const std::vector<Ray> r = {{{0.01, 0.01, 1.01}, {1, 0, 0}}};
  std::vector<RayHit> a(1), b(1);
  // The hit voxel's centre is at x = 5.05, 5.04 m from the origin.
  for (double range : {5.0, 5.03, 5.05, 6.0}) {
    embree.cast(r, range, a);
    octo.cast(r, range, b);
    CHECK(a[0].hit == (range >= 5.04));
    CHECK(b[0].hit == a[0].hit);
  }
}

TEST_CASE("a ray starting inside an occupied voxel hits that voxel") {
  test::Scene s;
  s.add({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0});
  const auto tree = s.tree();
  visibility::EmbreeRayCaster embree(tree);
  const std::vector<Ray> r = {{{0.55, 0.55, 0.55}, {1, 0, 0}}};
  std::vector<RayHit> a(1);
  embree.cast(r, 10, a);
  CHECK(a[0].hit);
  CHECK(a[0].key == key_at(0.1, 0.55, 0.55, 0.55));
}

TEST_CASE("random boxes: Embree and castRay agree with the analytic hits") {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> cell(-30, 30), size(1, 8);
  test::Scene s;
  for (int i = 0; i < 25; ++i) {
    const Vector3d lo(cell(rng) * 0.1, cell(rng) * 0.1, (std::abs(cell(rng)) % 20) * 0.1);
    s.add(lo, lo + Vector3d(size(rng) * 0.1, size(rng) * 0.1, size(rng) * 0.1));
  }
  std::vector<Ray> rays;
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 4000; ++i) {
    Vector3d d(u(rng), u(rng), u(rng));
    if (d.norm() < 1e-3) continue;
    rays.push_back({Vector3d(u(rng) * 0.5, u(rng) * 0.5, 1.31), d.normalized()});
  }
  check_against_analytic(s, rays, 6.0);
}

TEST_CASE("the mesh merges faces into few rectangles and keeps the voxel count") {
  test::Scene s;
  s.add({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0});  // a 10 × 10 × 10 cube of voxels
  const auto tree = s.tree();
  visibility::EmbreeRayCaster embree(tree, {}, visibility::EmbreeOptions{});
  CHECK(embree.stats().occupied_voxels == 1000);
  CHECK(embree.stats().exposed_faces == 600);
  CHECK(embree.stats().rectangles == 6);  // one per side of the cube
  CHECK(embree.stats().triangles == 12);
}

TEST_CASE("update() equals a fresh caster after voxels change") {
  auto scene = closed_room();
  auto tree = scene.tree();
  visibility::EmbreeOptions opt;
  opt.chunk_voxels = 8;
  visibility::EmbreeRayCaster embree(tree, {}, opt);
  // Knock a hole into the east wall and add a pillar.
  for (double y = 1.05; y < 1.6; y += 0.1)
    for (double z = 1.05; z < 1.6; z += 0.1)
      for (double x = 4.05; x < 4.2; x += 0.1) tree.updateNode(octomap::point3d(x, y, z), false);
  for (double z = 0.05; z < 2.5; z += 0.1) tree.updateNode(octomap::point3d(2.55, 2.05, z), true);
  embree.update(tree, {1.0, 1.0, 0.0}, {4.2, 2.1, 2.5});
  visibility::EmbreeRayCaster fresh(tree, {}, opt);
  CHECK(embree.stats().rectangles == fresh.stats().rectangles);
  CHECK(embree.stats().exposed_faces == fresh.stats().exposed_faces);
  CHECK(embree.stats().occupied_voxels == fresh.stats().occupied_voxels);
  for (double theta : {0.0, 1.0, 2.0, 3.0}) {
    const auto rays = camera_rays(1.537, 1.291, theta);
    std::vector<RayHit> a(rays.size()), b(rays.size());
    embree.cast(rays, kRange, a);
    fresh.cast(rays, kRange, b);
    for (std::size_t i = 0; i < rays.size(); ++i)
      REQUIRE((a[i].hit == b[i].hit && (!a[i].hit || a[i].key == b[i].key)));
  }
}

TEST_CASE("the hit voxel does not depend on how faces were merged, even on rectangle edges") {
  // chunk_voxels = 1 cuts every wall into 1-voxel-wide rectangles, so many rays meet the shared
  // edge of two coplanar rectangles; the voxel must be the one the default mesh gives.
  test::Scene s = closed_room();
  s.add({1.0, 1.0, 0.0}, {1.3, 2.0, 1.2});  // a table block with edges on voxel boundaries
  const auto tree = s.tree();
  visibility::EmbreeOptions one;
  one.chunk_voxels = 1;
  visibility::EmbreeRayCaster merged(tree), split(tree, {}, one);
  CHECK(split.stats().rectangles > 4 * merged.stats().rectangles);
  // Rays through voxel corners and edges: from voxel-boundary origins along lattice directions.
  std::vector<Ray> rays;
  for (int a = -8; a <= 8; ++a)
    for (int b = -4; b <= 4; ++b) {
      rays.push_back({Vector3d(2.0, 1.5, 1.3), Vector3d(1.0, 0.1 * a, 0.1 * b).normalized()});
      rays.push_back({Vector3d(2.0, 1.5, 1.3), Vector3d(-1.0, 0.1 * a, 0.1 * b).normalized()});
      rays.push_back({Vector3d(2.0, 1.5, 1.3), Vector3d(0.1 * a, 1.0, 0.1 * b).normalized()});
    }
  for (double theta : {0.0, 0.7, 2.1, 3.9}) {
    const auto cam = camera_rays(1.537, 1.291, theta);
    rays.insert(rays.end(), cam.begin(), cam.end());
  }
  std::vector<RayHit> a(rays.size()), b(rays.size());
  merged.cast(rays, kRange, a);
  split.cast(rays, kRange, b);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    INFO("ray " << i << " dir " << rays[i].direction.transpose() << " merged " << a[i].key[0] << " " << a[i].key[1]
                << " " << a[i].key[2] << " split " << b[i].key[0] << " " << b[i].key[1] << " " << b[i].key[2]);
    REQUIRE(a[i].hit);
    REQUIRE((b[i].hit && a[i].key == b[i].key));
  }
}

TEST_CASE("cast_from (one origin, float directions) equals cast on the same rays") {
  const auto tree = closed_room().tree();
  visibility::EmbreeRayCaster embree(tree);
  visibility::OctomapRayCaster octo(tree);
  const visibility::CameraRayGrid grid{world::CameraParameters{}};
  std::vector<Eigen::Vector3f> dirs;
  grid.directions(0.9, dirs);
  const Eigen::Vector3f origin = grid.origin(1.537, 1.291);
  std::vector<Ray> rays(dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) rays[i] = {origin.cast<double>(), dirs[i].cast<double>()};
  for (const visibility::RayCaster* c :
       {static_cast<const visibility::RayCaster*>(&embree), static_cast<const visibility::RayCaster*>(&octo)}) {
    std::vector<RayHit> a(rays.size()), b(rays.size());
    c->cast(rays, kRange, a);
    c->cast_from(origin, dirs, kRange, b);
    INFO(c->name());
    for (std::size_t i = 0; i < rays.size(); ++i)
      REQUIRE((a[i].hit == b[i].hit && (!a[i].hit || a[i].key == b[i].key)));
  }
  // A subset of the grid's directions is the same rays.
  const std::vector<std::uint32_t> which = {0, 17, 4242, 9999};
  std::vector<Eigen::Vector3f> some;
  grid.directions(0.9, which, some);
  REQUIRE(some.size() == which.size());
  for (std::size_t i = 0; i < which.size(); ++i) CHECK(some[i] == dirs[which[i]]);
}

TEST_CASE("update() above the meshed height range rebuilds and still equals a fresh caster") {
  auto tree = closed_room().tree();
  visibility::EmbreeRayCaster embree(tree);
  // A beam 2 m above the ceiling: outside the column bitsets' z range.
  for (double x = 0.05; x < 4.0; x += 0.1) tree.updateNode(octomap::point3d(x, 1.55f, 4.75f), true);
  embree.update(tree, {0.0, 1.5, 4.7}, {4.0, 1.6, 4.8});
  visibility::EmbreeRayCaster fresh(tree);
  CHECK(embree.stats().occupied_voxels == fresh.stats().occupied_voxels);
  CHECK(embree.stats().rectangles == fresh.stats().rectangles);
  const std::vector<Ray> up = {{{2.02, 1.53, 3.0}, {0, 0, 1}}};  // from above the ceiling
  std::vector<RayHit> h(1);
  embree.cast(up, kRange, h);
  REQUIRE(h[0].hit);
  CHECK(h[0].key == key_at(0.1, 2.05, 1.55, 4.75));
}

TEST_CASE("bad input: sizes, range, unknown space, empty tree") {
  const auto tree = closed_room().tree();
  visibility::EmbreeRayCaster embree(tree);
  visibility::OctomapRayCaster octo(tree);
  const std::vector<Ray> r = {{{1, 1, 1}, {1, 0, 0}}};
  std::vector<RayHit> wrong(2), ok(1);
  CHECK_THROWS_AS(embree.cast(r, 10, wrong), InvalidArgument);
  CHECK_THROWS_AS(octo.cast(r, 10, wrong), InvalidArgument);
  CHECK_THROWS_AS(embree.cast(r, 0, ok), InvalidArgument);
  CHECK_THROWS_AS(octo.cast(r, -1, ok), InvalidArgument);
  CHECK_THROWS_AS(visibility::EmbreeRayCaster(tree, visibility::RayCastOptions{false}), InvalidArgument);
  CHECK_FALSE(visibility::RayCastOptions{}.validate());
  CHECK_FALSE(visibility::EmbreeOptions{}.validate());
  visibility::EmbreeOptions bad;
  bad.chunk_voxels = 0;
  REQUIRE(bad.validate());
  CHECK(bad.validate()->field == "chunk_voxels");
  CHECK_THROWS_AS(visibility::EmbreeRayCaster(tree, {}, bad), InvalidArgument);
  bad.chunk_voxels = 65;  // a chunk row must fit one 64-bit word
  CHECK_THROWS_AS(visibility::EmbreeRayCaster(tree, {}, bad), InvalidArgument);
  CHECK_THROWS_WITH(visibility::EmbreeRayCaster(tree, {}, bad),
                    "EmbreeOptions::chunk_voxels: must be in [1, 64] (got 65)");
  // Unknown space: transparent by default, a stop without hit when not ignored (OctoMap only).
  CHECK(visibility::make_ray_caster(tree, visibility::RayCasterBackend::Embree, {false})->name() == "octomap");
  octomap::OcTree empty(0.05);
  visibility::EmbreeRayCaster none(empty);
  none.cast(r, 10, ok);
  CHECK_FALSE(ok[0].hit);
  CHECK(none.stats().triangles == 0);
}

TEST_CASE("unknown space stops rays when not ignored") {
  test::Scene s;
  s.add({3.0, -1.0, 0.0}, {3.1, 1.0, 2.0});
  auto tree = s.tree();
  // Free space along x from 0 to 1 m only; beyond is unknown.
  for (double x = 0.05; x < 1.0; x += 0.1) tree.updateNode(octomap::point3d(x, 0.05, 1.05), false);
  const std::vector<Ray> r = {{{0.05, 0.05, 1.05}, {1, 0, 0}}};
  std::vector<RayHit> a(1);
  visibility::OctomapRayCaster(tree, {true}).cast(r, 10, a);
  CHECK(a[0].hit);
  visibility::OctomapRayCaster(tree, {false}).cast(r, 10, a);
  CHECK_FALSE(a[0].hit);
}

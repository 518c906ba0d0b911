// detail:: interest boxes: which voxels are of interest (centre inside a box), where a ray leaves
// the grown boxes, and which rays of a unit can reach one (every ray that meets a box, and the
// bounds of their segments).
#include <catch2/catch.hpp>

#include <numbers>
#include <vector>

#include "scenes.hpp"
#include "visibility/detail/interest.hpp"

using namespace qaview;
using visibility::detail::Interest;
using visibility::detail::pack;

namespace {

world::Box3 box(Eigen::Vector3d lo, Eigen::Vector3d hi) {
  world::Box3 b;
  b.min = lo;
  b.max = hi;
  return b;
}

}  // namespace

TEST_CASE("interest: a voxel belongs when its centre lies in a box") {
  octomap::OcTree tree(0.1);
  const std::vector<world::Box3> boxes{box({0.0, 0.0, 0.0}, {1.0, 0.5, 2.0})};
  const Interest in(boxes, tree);
  CHECK(in.restricts());
  CHECK(in.contains(pack(tree.coordToKey(0.05, 0.05, 0.05))));
  CHECK(in.contains(pack(tree.coordToKey(0.95, 0.45, 1.95))));
  CHECK_FALSE(in.contains(pack(tree.coordToKey(1.05, 0.25, 1.0))));   // centre 1.05 > 1.0
  CHECK_FALSE(in.contains(pack(tree.coordToKey(-0.05, 0.25, 1.0))));  // centre -0.05 < 0
  CHECK_FALSE(in.contains(pack(tree.coordToKey(0.5, 0.55, 1.0))));
  // A box narrower than a voxel between two centres holds none.
  const std::vector<world::Box3> thin{box({0.01, 0.0, 0.0}, {0.04, 1.0, 1.0})};
  CHECK_FALSE(Interest(thin, tree).contains(pack(tree.coordToKey(0.05, 0.5, 0.5))));
  // No boxes: everything.
  CHECK_FALSE(Interest().restricts());
  CHECK(Interest().contains(pack(tree.coordToKey(-9.0, 9.0, 0.0))));
}

TEST_CASE("interest: where a ray leaves the grown boxes, within the range") {
  octomap::OcTree tree(0.1);
  const std::vector<world::Box3> boxes{box({2.0, -1.0, 0.0}, {3.0, 1.0, 2.0}), box({5.0, -1.0, 0.0}, {6.0, 1.0, 2.0})};
  const Interest in(boxes, tree);
  const Eigen::Vector3d o(0, 0, 1), x(1, 0, 0);
  // Grown by a voxel: the first box is left at 3.1, the second at 6.1.
  CHECK(in.exit_distance(o, x, 4.0) == Approx(3.1));
  CHECK(in.exit_distance(o, x, 10.0) == Approx(6.1));
  CHECK(in.exit_distance(o, x, 5.5) == Approx(5.5));  // inside the second when the range ends
  CHECK(in.exit_distance(o, x, 1.8) < 0);             // ends before the first
  CHECK(in.exit_distance(o, -x, 10.0) < 0);           // facing away
  CHECK(in.exit_distance(o, Eigen::Vector3d(0, 1, 0), 10.0) < 0);
  CHECK(in.exit_distance(Eigen::Vector3d(2.5, 0, 1), Eigen::Vector3d(0, 0, 1), 10.0) == Approx(1.1));  // from inside
}

TEST_CASE("unit_interest: every ray that meets a grown box, and bounds holding their segments") {
  octomap::OcTree tree(0.1);
  auto camera = test::small_camera();
  const visibility::detail::UnitCaster caster(camera, false);
  const std::vector<topology::Viewpoint> views{{1, 1, 0.0, 0.0, 0.0}, {2, 1, 0.0, 0.0, 3.14159}};
  const auto units = caster.units(views);
  const std::vector<world::Box3> boxes{box({3.0, -0.5, 0.0}, {3.5, 0.5, 1.5})};
  const Interest in(boxes, tree);
  visibility::detail::InterestScratch scratch;
  const auto facing = visibility::detail::unit_interest(caster, units[0], in, 0.1, scratch);
  std::vector<Eigen::Vector3f> dirs;
  caster.directions(units[0], dirs);
  REQUIRE_FALSE(facing.rays.empty());
  CHECK(facing.rays.size() < dirs.size());  // the box is narrower than the field of view
  // Exactly the rays whose segment meets the grown box, by an independent slab test on the
  // analytic scene.
  test::Scene grown;
  grown.boxes.push_back({Eigen::Vector3d(boxes[0].min.array() - 0.1), Eigen::Vector3d(boxes[0].max.array() + 0.1)});
  const Eigen::Vector3d o = caster.origin(units[0]).cast<double>();
  std::vector<std::uint32_t> expected;
  for (std::size_t n = 0; n < dirs.size(); ++n) {
    const auto t = grown.first_t({o, dirs[n].cast<double>().normalized()}, camera.max_range_m);
    if (t && *t <= camera.max_range_m) expected.push_back(static_cast<std::uint32_t>(n));
  }
  CHECK(facing.rays == expected);
  // The bounds hold the camera and the box's far side, and stop short of the range.
  CHECK((facing.bounds.min.array() <= o.array()).all());
  CHECK(facing.bounds.max.x() >= 3.6);
  CHECK(facing.bounds.max.x() < 3.6 + 0.3);
  const auto away = visibility::detail::unit_interest(caster, units[1], in, 0.1, scratch);
  CHECK(away.rays.empty());
  CHECK(away.bounds.empty());
}

TEST_CASE(
    "unit_interest on panoramas: the rays a slab test over every ray finds, for boxes around and over the camera") {
  octomap::OcTree tree(0.1);
  auto camera = test::small_camera();
  const visibility::detail::UnitCaster caster(camera, true);
  std::vector<topology::Viewpoint> views;
  for (int k = 0; k < 12; ++k) views.push_back({k, 1, 0.3, -0.2, k * std::numbers::pi / 6});
  const auto units = caster.units(views);
  REQUIRE(units.size() == 1);
  REQUIRE(units[0].panoramic);
  std::vector<Eigen::Vector3f> dirs;
  caster.directions(units[0], dirs);
  const Eigen::Vector3d o = caster.origin(units[0]).cast<double>();
  const std::vector<std::vector<world::Box3>> cases{
      {box({3.0, -0.5, 0.0}, {3.5, 0.5, 1.5})},                                            // ahead
      {box({-4.0, 1.0, 0.5}, {-3.0, 2.5, 2.0}), box({1.0, -6.0, 0.0}, {2.0, -5.5, 0.2})},  // two, behind
      {box({-0.5, -1.0, 0.0}, {1.0, 0.5, 0.3})},                                           // under the camera
      {box({-9.0, -9.0, 0.0}, {-8.5, -8.5, 1.0})}};                                        // out of range
  visibility::detail::InterestScratch scratch;
  for (const auto& boxes : cases) {
    const Interest in(boxes, tree);
    const auto got = visibility::detail::unit_interest(caster, units[0], in, 0.1, scratch);
    std::vector<std::uint32_t> expected;
    for (std::size_t n = 0; n < dirs.size(); ++n)
      if (in.exit_distance(o, dirs[n].cast<double>().normalized(), camera.max_range_m) >= 0)
        expected.push_back(static_cast<std::uint32_t>(n));
    CHECK(got.rays == expected);
    CHECK(got.bounds.empty() == expected.empty());
  }
}

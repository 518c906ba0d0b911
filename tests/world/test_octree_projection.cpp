// The 2D map derived from an octree (worlds given as an OctoMap only).
#include <catch2/catch.hpp>

#include "qaview/core/error.hpp"
#include "qaview/world/octree_projection.hpp"

using namespace qaview;

namespace {

/// Marks every 0.1 m voxel whose centre lies in [lo, hi) occupied.
void fill(octomap::OcTree& tree, const octomap::point3d& lo, const octomap::point3d& hi) {
  const double r = tree.getResolution();
  for (double x = lo.x() + r / 2; x < hi.x(); x += r)
    for (double y = lo.y() + r / 2; y < hi.y(); y += r)
      for (double z = lo.z() + r / 2; z < hi.z(); z += r) tree.updateNode(octomap::point3d(x, y, z), true);
}

}  // namespace

TEST_CASE("project_octree: occupied columns between 0.1 and 2.0 m, the floor alone is free") {
  octomap::OcTree tree(0.1);
  fill(tree, {0.0, 0.0, -0.1}, {1.0, 1.0, 0.0});  // floor
  fill(tree, {0.5, 0.0, 0.0}, {0.6, 1.0, 1.0});   // a wall at x 0.5..0.6
  const auto map = world::project_octree(tree);
  REQUIRE(map.width() == 10);
  REQUIRE(map.height() == 10);
  CHECK(map.geometry().origin.x() == Catch::Detail::Approx(0.0).margin(1e-9));
  for (int cy = 0; cy < 10; ++cy)
    for (int cx = 0; cx < 10; ++cx)
      CHECK(map.state(cx, cy) == (cx == 5 ? world::CellState::Occupied : world::CellState::Free));
  CHECK_THROWS_AS(world::project_octree(tree, 1.0, 0.5), InvalidArgument);
  CHECK(world::project_octree(octomap::OcTree(0.1)).width() == 0);
}

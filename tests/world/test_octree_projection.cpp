// The 2D map derived from an octree (worlds given as an OctoMap only).
#include <catch2/catch.hpp>

#include <cmath>

#include "qaview/core/error.hpp"
#include "qaview/world/octree_projection.hpp"
#include "scanned_building.hpp"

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

TEST_CASE("project_octree of a scanned building: free inside, occupied walls, unknown where no ray went") {
  const world::VoxelMap scans = test::scanned_building();
  const world::OctreeProjection p = world::project_octree(scans.octree(), world::ProjectionOptions{});
  CHECK(p.free_space == world::FreeSpace::Derive);  // the tree holds free space
  const auto& g = p.map.geometry();
  // The window let rays reach the ground outside: the map reaches beyond the south wall.
  CHECK(g.origin.y() < -1.0);
  // A column south of the building can only have been seen through the window: the line from
  // some scan origin to it crosses the south wall within the window (a cell of slack).
  const auto through_window = [](const Eigen::Vector2d& c) {
    for (const Eigen::Vector3d& o : test::scan_origins()) {
      const double t = (o.y() - 0.1) / (o.y() - c.y());
      const double x = o.x() + t * (c.x() - o.x());
      if (x > 1.5 - 0.1 && x < 3.0 + 0.1) return true;
    }
    return false;
  };
  std::size_t free_outside = 0, unknown_outside = 0, free_off_cone = 0, free_deep_inside = 0, deep_inside = 0, wall = 0,
              wall_occupied = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Eigen::Vector2d c = g.cell_center(cx, cy);
      const auto s = p.map.state(cx, cy);
      const bool in = test::inside_building(c.x(), c.y());
      if (c.y() < -0.05) {
        free_outside += s == world::CellState::Free;
        unknown_outside += s == world::CellState::Unknown;
        free_off_cone += s == world::CellState::Free && !through_window(c);
      }
      if (in && c.x() > 0.5 && c.x() < 9.5 && c.y() > 0.5 && c.y() < 5.5 && std::abs(c.x() - 5.0) > 0.4) {
        ++deep_inside;
        free_deep_inside += s == world::CellState::Free;
      }
      const bool on_wall =
          (c.y() > 0.2 && c.y() < 5.8 && (std::abs(c.x() - 0.1) < 0.05 || std::abs(c.x() - 9.9) < 0.05));
      wall += on_wall;
      wall_occupied += on_wall && s == world::CellState::Occupied;
    }
  // Inside, the scans saw (nearly) everything free; the walls are obstacles.
  CHECK(free_deep_inside >= deep_inside * 99 / 100);
  CHECK(wall_occupied >= wall * 95 / 100);
  // Outside, only the cone through the window is free; the rest of the bounding box is unknown.
  CHECK(free_outside > 0);
  CHECK(free_off_cone == 0);
  CHECK(unknown_outside > free_outside / 4);
  CHECK(p.free_cells + p.occupied_cells + p.unknown_cells == g.size());
  // Assumed free (the occupied-only rule), every unobstructed column would be free.
  world::ProjectionOptions assume;
  assume.free_space = world::FreeSpace::AssumeFree;
  const auto a = world::project_octree(scans.octree(), assume);
  CHECK(a.unknown_cells == 0);
  CHECK(a.free_cells == p.free_cells + p.unknown_cells);
}

TEST_CASE(
    "project_octree: a band with neither free nor occupied voxels is an error, occupied-only trees keep the old rule") {
  octomap::OcTree floor_only(0.1);
  fill(floor_only, {0.0, 0.0, -0.1}, {1.0, 1.0, 0.0});
  try {
    world::project_octree(floor_only);
    FAIL("no error");
  } catch (const InvalidArgument& e) {
    CHECK(e.parameter() == "tree");
    CHECK_THAT(e.what(), Catch::Contains("[0.1, 2] m"));
  }
  // A free voxel in the band is enough to tell: everything else is unknown.
  floor_only.updateNode(octomap::point3d(0.55, 0.55, 1.0), false);
  const auto p = world::project_octree(floor_only, world::ProjectionOptions{});
  CHECK(p.free_space == world::FreeSpace::Derive);
  CHECK(p.free_cells == 1);
  CHECK(p.unknown_cells == p.map.geometry().size() - 1);
  // Occupied-only (the corridor models of the original system): free where no obstacle, as before.
  octomap::OcTree walls(0.1);
  fill(walls, {0.0, 0.0, 0.0}, {0.1, 1.0, 1.0});
  fill(walls, {0.0, 0.0, -0.1}, {1.0, 1.0, 0.0});
  const auto o = world::project_octree(walls, world::ProjectionOptions{});
  CHECK(o.free_space == world::FreeSpace::AssumeFree);
  CHECK(o.unknown_cells == 0);
  CHECK(o.occupied_cells == 10);
  world::ProjectionOptions bad;
  bad.max_z_m = std::nan("");
  CHECK_THROWS_AS(world::project_octree(walls, bad), InvalidArgument);
}

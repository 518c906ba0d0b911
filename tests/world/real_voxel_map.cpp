// VoxelMap and the information field on the real corridor model of the UW CSE 4th floor
// (../shared/data/uw-cse).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <unordered_set>
#include <vector>

#include "qaview/world/information_field.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"
#include "test_support.hpp"

using qaview::world::VoxelMap;

namespace {
const std::filesystem::path kModel = "real-floor4_corridor-model.bt";
}

TEST_CASE("real corridor .bt: an OcTree at 0.05 m whose stored leaves are all occupied", "[real][voxel_map]") {
  const VoxelMap m = VoxelMap::load(qaview::test::uw_cse() / kModel);
  const octomap::OcTree& t = m.octree();
  CHECK(t.getTreeType() == "OcTree");
  CHECK(m.resolution() == 0.05);

  // octomap's own reader sees the same tree.
  octomap::OcTree reference(0.05);
  REQUIRE(reference.readBinary((qaview::test::uw_cse() / kModel).string()));
  CHECK(t.size() == reference.size());
  CHECK(t.getNumLeafNodes() == reference.getNumLeafNodes());

  // Independent count: expand every stored leaf into its finest voxels by metric coordinates
  // (leaf centre and side), not by key arithmetic as VoxelMap does.
  const double res = m.resolution();
  std::unordered_set<octomap::OcTreeKey, octomap::OcTreeKey::KeyHash> expanded;
  std::size_t free_leaves = 0, leaves = 0, bad_sides = 0;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    ++leaves;
    if (!t.isNodeOccupied(*it)) {
      ++free_leaves;
      continue;
    }
    const double side = it.getSize();
    const int n = static_cast<int>(std::lround(side / res));
    if (n != (1 << (16 - it.getDepth()))) ++bad_sides;
    const octomap::point3d c = it.getCoordinate();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const double x = c.x() - side / 2 + (i + 0.5) * res, y = c.y() - side / 2 + (j + 0.5) * res,
                       z = c.z() - side / 2 + (k + 0.5) * res;
          expanded.insert(t.coordToKey(x, y, z));
        }
  }
  CHECK(bad_sides == 0);
  CHECK(free_leaves == 0);
  CHECK(leaves > 100000);
  CHECK(expanded.size() > leaves);  // some leaves are pruned blocks
  CHECK(m.occupied_count() == expanded.size());

  std::size_t visited = 0, outside = 0;
  m.for_each_occupied([&](const octomap::OcTreeKey& key, const Eigen::Vector3d&) {
    ++visited;
    if (expanded.count(key) == 0) ++outside;
  });
  CHECK(visited == expanded.size());
  CHECK(outside == 0);

  // Walls of a 2 m model standing on the floor, spanning a building floor.
  const auto b = m.bounds();
  CHECK(std::abs(b.min.z()) < 0.06);
  CHECK(std::abs(b.max.z() - 2.0) < 0.11);
  CHECK(b.max.x() - b.min.x() > 20.0);
  CHECK(b.max.y() - b.min.y() > 20.0);
  CHECK(b.max.x() - b.min.x() < 200.0);
  CHECK(b.max.y() - b.min.y() < 200.0);
}

TEST_CASE("real corridor .bt: save and load again keep every leaf", "[real][voxel_map]") {
  const VoxelMap m = VoxelMap::load(qaview::test::uw_cse() / kModel);
  const qaview::test::TempDir dir;
  m.save(dir / "corridor.bt");
  const VoxelMap r = VoxelMap::load(dir / "corridor.bt");
  CHECK(r.octree().size() == m.octree().size());
  CHECK(r.occupied_count() == m.occupied_count());
  auto a = m.octree().begin_leafs(), b = r.octree().begin_leafs();
  std::size_t mismatches = 0;
  for (; a != m.octree().end_leafs() && b != r.octree().end_leafs(); ++a, ++b)
    if (a.getKey() != b.getKey() || a.getDepth() != b.getDepth()) ++mismatches;
  CHECK(mismatches == 0);
}

TEST_CASE("real corridor .bt: information field of the CSE491 region", "[real][information_field]") {
  const auto dir = qaview::test::uw_cse();
  const VoxelMap m = VoxelMap::load(dir / kModel);
  const qaview::world::OccupancyMap map = qaview::world::load_occupancy_map(dir / "real-floor4_corridor.yaml");
  const qaview::world::MapGeometry& g = map.geometry();
  const qaview::world::Location region = qaview::world::load_region_yaml(dir / "CSE491-region.yaml");
  // A non-uniform, unnormalised per-cell target so that a voxel credited to the wrong column shows.
  std::vector<double> t(g.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i % 7);
  const qaview::world::InformationField f = qaview::world::compute_information_field(m, g, region, t);

  // Independent computation: every occupied voxel, its cell by floor((x - origin) / resolution),
  // inside the region by contains() at the cell centre; columns counted in a map.
  std::map<std::size_t, std::size_t> column;
  m.for_each_occupied([&](const octomap::OcTreeKey&, const Eigen::Vector3d& c) {
    const int cx = static_cast<int>(std::floor((c.x() - g.origin.x()) / g.resolution));
    const int cy = static_cast<int>(std::floor((c.y() - g.origin.y()) / g.resolution));
    if (!g.contains(cx, cy) || !qaview::world::contains(region.area, g.cell_center(cx, cy))) return;
    if (t[g.index(cx, cy)] > 0) ++column[g.index(cx, cy)];
  });
  std::size_t voxels = 0;
  double total = 0;
  for (const auto& [index, n] : column) {
    voxels += n;
    total += t[index];
  }
  REQUIRE(voxels > 100);  // the corridor model has some walls inside the room (857 voxels)
  CHECK(f.voxels.size() == voxels);
  CHECK(f.total_weight == Approx(total));
  std::size_t wrong = 0;
  for (const auto& v : f.voxels) {
    const Eigen::Vector3d c = m.center(v.key);
    const Eigen::Vector2i cell = g.world_to_cell(c.head<2>());
    const auto it = column.find(g.index(cell.x(), cell.y()));
    if (it == column.end() || std::abs(v.weight - t[it->first] / static_cast<double>(it->second)) > 1e-12) ++wrong;
  }
  CHECK(wrong == 0);
}

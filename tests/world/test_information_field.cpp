// The information field P(I=1 | x, z) on hand-made scenes with hand-computed weights.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>

#include "qaview/core/error.hpp"
#include "qaview/world/information_field.hpp"

using namespace qaview::world;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

namespace {

MapGeometry grid(int w, int h, double res) {
  MapGeometry g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  return g;
}

Location square(const std::string& id, double x0, double y0, double x1, double y1) {
  Location l;
  l.id = id;
  l.area = {Polygon{{V2(x0, y0), V2(x1, y0), V2(x1, y1), V2(x0, y1)}, {}}};
  return l;
}

/// Occupies `n` voxels (0.05 m) of the column at (x, y) from z = z0.
void column(VoxelMap& m, double x, double y, int n, double z0 = 0.0) {
  for (int k = 0; k < n; ++k) m.set_occupied(V3(x, y, z0 + 0.025 + 0.05 * k));
}

/// Weight per column (x, y centre, rounded to mm) and the number of voxels with it.
std::map<std::pair<long, long>, std::pair<int, double>> by_column(const VoxelMap& m, const InformationField& f) {
  std::map<std::pair<long, long>, std::pair<int, double>> out;
  for (const auto& v : f.voxels) {
    const V3 c = m.center(v.key);
    auto& e = out[{std::lround(c.x() * 1000), std::lround(c.y() * 1000)}];
    if (e.first > 0) CHECK(e.second == Approx(v.weight));  // uniform within a column
    ++e.first;
    e.second = v.weight;
  }
  return out;
}

}  // namespace

TEST_CASE("information field: explicit target cells spread over each column", "[information_field]") {
  // 4 × 2 cells of 0.05 m; l covers cells (0..1, 0..1).
  const MapGeometry g = grid(4, 2, 0.05);
  const Location l = square("l", 0.0, 0.0, 0.1, 0.1);
  VoxelMap m(0.05);
  column(m, 0.025, 0.025, 40);                   // cell (0, 0): a 2 m wall
  column(m, 0.075, 0.025, 10);                   // cell (1, 0)
  column(m, 0.025, 0.075, 1, 1.0);               // cell (0, 1): one voxel, but t has no mass there
  column(m, 0.125, 0.025, 5);                    // cell (2, 0): outside l
  m.set_occupied(V3(0.075, 0.075, 0.5), false);  // cell (1, 1): free only
  std::vector<double> t(g.size(), 0.0);
  t[g.index(0, 0)] = 0.2;
  t[g.index(1, 0)] = 0.3;
  t[g.index(1, 1)] = 0.1;  // no occupied voxel: no weight
  t[g.index(2, 0)] = 0.4;  // outside l

  const InformationField f = compute_information_field(m, g, l, t);
  REQUIRE(f.voxels.size() == 50);
  const auto cols = by_column(m, f);
  REQUIRE(cols.size() == 2);
  CHECK(cols.at({25, 25}).first == 40);
  CHECK(cols.at({25, 25}).second == Approx(0.2 / 40));
  CHECK(cols.at({75, 25}).first == 10);
  CHECK(cols.at({75, 25}).second == Approx(0.3 / 10));
  CHECK(f.total_weight == Approx(0.5));
  CHECK(std::is_sorted(f.voxels.begin(), f.voxels.end(),
                       [](const WeightedVoxel& a, const WeightedVoxel& b) { return key_less(a.key, b.key); }));
  for (std::size_t i = 1; i < f.voxels.size(); ++i) CHECK(f.voxels[i - 1].key != f.voxels[i].key);

  CHECK_THROWS_AS(compute_information_field(m, g, l, std::vector<double>(3, 0.1)), qaview::InvalidArgument);
  // A location over empty space: an empty field, not an error.
  const InformationField none = compute_information_field(m, g, square("e", 0.15, 0.05, 0.2, 0.1), t);
  CHECK(none.voxels.empty());
  CHECK(none.total_weight == 0.0);
}

TEST_CASE("information field: a column is an M2D cell, pruned voxels included", "[information_field]") {
  // Cells of 0.1 m over voxels of 0.05 m: cell (0, 0) holds 4 voxel columns. A 2×2×2 block
  // (prunes to one octree leaf) and one more voxel give 9 occupied voxels over that cell.
  const MapGeometry g = grid(2, 1, 0.1);
  VoxelMap m(0.05);
  for (double x : {0.025, 0.075})
    for (double y : {0.025, 0.075})
      for (double z : {0.025, 0.075}) m.set_occupied(V3(x, y, z));
  m.set_occupied(V3(0.025, 0.075, 1.525));
  column(m, 0.125, 0.025, 3);  // cell (1, 0)
  m.octree().prune();
  REQUIRE(m.octree().getNumLeafNodes() < 9 + 3);
  const std::vector<double> t = {0.25, 0.75};
  const InformationField f = compute_information_field(m, g, square("all", 0.0, 0.0, 0.2, 0.1), t);
  REQUIRE(f.voxels.size() == 12);
  int first = 0, second = 0;
  for (const auto& v : f.voxels) {
    if (m.center(v.key).x() < 0.1) {
      ++first;
      CHECK(v.weight == Approx(0.25 / 9));
    } else {
      ++second;
      CHECK(v.weight == Approx(0.75 / 3));
    }
  }
  CHECK(first == 9);
  CHECK(second == 3);
  CHECK(f.total_weight == Approx(1.0));
}

TEST_CASE("information field from a semantic map and a descriptor", "[information_field]") {
  const MapGeometry g = grid(4, 2, 0.05);
  SemanticMap s;
  s.locations.push_back(square("cse101", 0.0, 0.0, 0.1, 0.1));
  TargetPrior stapler;  // uniform over the one cell (1, 0)
  stapler.target = "stapler";
  stapler.polygon = Polygon{{V2(0.05, 0.0), V2(0.1, 0.0), V2(0.1, 0.05), V2(0.05, 0.05)}, {}};
  s.targets.push_back(stapler);
  VoxelMap m(0.05);
  column(m, 0.025, 0.025, 40);
  column(m, 0.075, 0.025, 10);
  column(m, 0.025, 0.075, 1, 1.0);

  SECTION("any: uniform over the cells") {
    const InformationField f = compute_information_field(m, g, s, Descriptor{"cse101", "any"});
    const auto cols = by_column(m, f);
    REQUIRE(cols.size() == 3);
    CHECK(cols.at({25, 25}).second == Approx(1.0 / 8 / 40));
    CHECK(cols.at({75, 25}).second == Approx(1.0 / 8 / 10));
    CHECK(cols.at({25, 75}).second == Approx(1.0 / 8 / 1));
    CHECK(f.total_weight == Approx(3.0 / 8));
  }
  SECTION("a target") {
    const InformationField f = compute_information_field(m, g, s, Descriptor{"cse101", "stapler"});
    REQUIRE(f.voxels.size() == 10);
    for (const auto& v : f.voxels) CHECK(v.weight == Approx(0.1));
    CHECK(f.total_weight == Approx(1.0));
  }
  SECTION("errors") {
    CHECK_THROWS_AS(compute_information_field(m, g, s, Descriptor{"nowhere", "any"}), qaview::InvalidArgument);
    CHECK_THROWS_AS(compute_information_field(m, g, s, Descriptor{"cse101", "unicorn"}), qaview::InvalidArgument);
  }
}

TEST_CASE("information field: an update after flips equals a recomputation", "[information_field]") {
  // A rotated grid of 0.1 m cells over 0.05 m voxels (four voxel columns per cell), a location
  // with a hole in its mask (cells without target mass), and random voxels flipping both ways.
  MapGeometry g = grid(20, 12, 0.1);
  g.yaw = 0.3;
  g.origin = V2(-0.4, 0.2);
  const Location l = square("l", -0.5, 0.0, 1.2, 1.4);
  std::vector<double> t(g.size(), 0.0);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      if ((cx + cy) % 5 != 0) t[g.index(cx, cy)] = 0.01 * (1 + (cx * 7 + cy) % 4);
  VoxelMap m(0.05);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-1.0, 1.8), y(-0.5, 2.0), z(0.0, 1.5);
  for (int i = 0; i < 600; ++i) m.set_occupied(V3(x(rng), y(rng), z(rng)));
  const FieldInputs in = field_inputs(g, l, t);
  InformationField live = compute_information_field(m, g, in);
  REQUIRE_FALSE(live.voxels.empty());
  int updates = 0;
  for (int round = 0; round < 20; ++round) {
    std::vector<octomap::OcTreeKey> flipped;
    const bool idle = round % 4 == 3;  // nothing flips: nothing to do
    for (int i = 0; i < (idle ? 0 : 15); ++i) {
      const V3 p(x(rng), y(rng), z(rng));
      const auto key = m.key(p);
      REQUIRE(key);
      const auto* n = m.octree().search(*key);
      const bool occupied = n && m.octree().isNodeOccupied(n);
      m.set_occupied(p, !occupied);
      flipped.push_back(*key);
    }
    const bool changed = update_information_field(live, m, g, in, flipped);
    const InformationField fresh = compute_information_field(m, g, in);
    INFO("round " << round);
    if (idle) CHECK_FALSE(changed);
    updates += changed ? 1 : 0;
    REQUIRE(live.voxels.size() == fresh.voxels.size());
    for (std::size_t i = 0; i < fresh.voxels.size(); ++i) {
      REQUIRE(live.voxels[i].key == fresh.voxels[i].key);
      REQUIRE(live.voxels[i].weight == fresh.voxels[i].weight);
    }
    CHECK(live.total_weight == fresh.total_weight);
  }
  CHECK(updates == 15);  // every round that flipped touched the location
  // A flip outside the location's cells changes nothing.
  const V3 far(5.0, 5.0, 1.0);
  m.set_occupied(far);
  CHECK_FALSE(update_information_field(live, m, g, in, {*m.key(far)}));
}

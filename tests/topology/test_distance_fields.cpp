// Distance fields: the exact EDT against brute force, and the skeleton of simple shapes.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "qaview/core/error.hpp"
#include "qaview/topology/distance_fields.hpp"

using namespace qaview;
using namespace qaview::topology;
using world::MapGeometry;
using world::OccupancyMap;

namespace {

/// Brute-force squared distance to the nearest site (with the virtual border when asked).
double brute(int w, int h, const std::vector<std::uint8_t>& s, int x, int y, bool border) {
  double best = std::numeric_limits<double>::infinity();
  for (int sy = -1; sy <= h; ++sy)
    for (int sx = -1; sx <= w; ++sx) {
      const bool outside = sx < 0 || sy < 0 || sx >= w || sy >= h;
      if (outside ? !border : !s[std::size_t(sy) * std::size_t(w) + std::size_t(sx)]) continue;
      best = std::min(best, double(sx - x) * (sx - x) + double(sy - y) * (sy - y));
    }
  return best;
}

OccupancyMap corridor(int length, int free_rows, int wall_rows = 2) {
  MapGeometry g;
  g.width = length;
  g.height = free_rows + 2 * wall_rows;
  g.resolution = 0.05;
  OccupancyMap m(g, world::kOccupiedValue);
  for (int y = wall_rows; y < wall_rows + free_rows; ++y)
    for (int x = 2; x < length - 2; ++x) m.set_value(x, y, world::kFreeValue);
  return m;
}

}  // namespace

TEST_CASE("the squared EDT and its nearest sites equal brute force on random grids") {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + int(rng() % 23), h = 1 + int(rng() % 19);
    const double density = (trial % 4 == 0) ? 0.0 : 0.02 + 0.3 * double(rng() % 100) / 100.0;
    std::vector<std::uint8_t> sites(std::size_t(w) * std::size_t(h));
    std::bernoulli_distribution b(density);
    for (auto& s : sites) s = b(rng) ? 1 : 0;
    for (const bool border : {false, true}) {
      const auto edt = squared_distance_transform(w, h, sites, border, true);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
          const double expected = brute(w, h, sites, x, y, border);
          INFO("trial " << trial << " border " << border << " cell " << x << "," << y);
          REQUIRE(edt.squared_distance[i] == expected);
          if (std::isinf(expected)) {
            CHECK(edt.nearest_x[i] == std::numeric_limits<std::int32_t>::min());
            continue;
          }
          // The nearest site is a site (or the border) at exactly that distance.
          const int sx = edt.nearest_x[i], sy = edt.nearest_y[i];
          const bool outside = sx < 0 || sy < 0 || sx >= w || sy >= h;
          CHECK((outside ? border : sites[std::size_t(sy) * std::size_t(w) + std::size_t(sx)] == 1));
          CHECK(double(sx - x) * (sx - x) + double(sy - y) * (sy - y) == expected);
        }
    }
  }
  CHECK_THROWS_AS(squared_distance_transform(3, 3, std::vector<std::uint8_t>(8)), InvalidArgument);
}

TEST_CASE("obstacle distance treats unknown cells and the map border as obstacles") {
  MapGeometry g;
  g.width = 9;
  g.height = 5;
  g.resolution = 0.1;
  OccupancyMap m(g, world::kFreeValue);
  m.set_value(4, 2, world::kUnknownValue);
  const DistanceFields f = compute_distance_fields(m);
  CHECK(f.obstacle[g.index(4, 2)] == 1);
  CHECK(f.obstacle_distance[g.index(4, 2)] == 0.0f);
  CHECK(f.obstacle_distance[g.index(3, 2)] == Approx(0.1));
  CHECK(f.obstacle_distance[g.index(0, 2)] == Approx(0.1));  // the border at x = -1
  CHECK(f.obstacle_distance[g.index(2, 2)] == Approx(0.2));
  CHECK(f.obstacle_distance[g.index(2, 1)] == Approx(std::min(0.2, std::hypot(0.2, 0.1))));
}

TEST_CASE("the skeleton of a straight corridor is its centre line") {
  // 15 free rows (0.75 m) between walls, 200 cells long: the centre line is row 2 + 7.
  const OccupancyMap m = corridor(200, 15);
  SkeletonOptions o;
  o.min_voronoi_dist_m = 0.1;
  o.min_spur_length_m = 0.5;
  const DistanceFields f = compute_distance_fields(m, o);
  const int centre = 2 + 7;
  int on_centre = 0, off_centre_middle = 0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (!f.skeleton[m.geometry().index(x, y)]) continue;
      if (y == centre)
        ++on_centre;
      else if (x > 20 && x < 180)
        ++off_centre_middle;
    }
  CHECK(off_centre_middle == 0);
  // Every centre cell away from the closed ends is on the skeleton.
  for (int x = 20; x <= 180; ++x) CHECK(f.skeleton[m.geometry().index(x, centre)] == 1);
  CHECK(on_centre >= 161);
  // d_C is the distance to the centre row.
  CHECK(f.skeleton_distance[m.geometry().index(100, centre + 3)] == Approx(0.15));
  CHECK(f.skeleton_distance[m.geometry().index(100, centre - 5)] == Approx(0.25));
}

TEST_CASE("no skeleton where the free space is narrower than twice min_voronoi_dist") {
  const OccupancyMap m = corridor(100, 9);  // half-width 0.25 m at the centre
  SkeletonOptions o;
  o.min_voronoi_dist_m = 0.25;
  const DistanceFields f = compute_distance_fields(m, o);
  for (const auto s : f.skeleton) REQUIRE(s == 0);
  CHECK(std::isinf(f.skeleton_distance[0]));
  o.min_voronoi_dist_m = -1;
  CHECK_THROWS_AS(compute_distance_fields(m, o), InvalidArgument);
}

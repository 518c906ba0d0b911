// Tests of rasterisation: location masks (hand-worked cell lists) and target distributions.

#include <cmath>
#include <numbers>
#include <numeric>
#include <set>
#include <utility>

#include <catch2/catch.hpp>

#include "qaview/core/error.hpp"
#include "qaview/world/rasterize.hpp"

using namespace qaview::world;
using Eigen::Vector2d;

namespace {

MapGeometry make_grid(int width, int height, double resolution, Vector2d origin) {
  MapGeometry g;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.origin = origin;
  return g;
}

Location location_of(Polygon p) {
  Location l;
  l.id = "room";
  l.area.push_back(std::move(p));
  return l;
}

std::set<std::pair<int, int>> cells_of(const MapGeometry& g, const std::vector<std::uint8_t>& mask) {
  std::set<std::pair<int, int>> cells;
  for (int cy = 0; cy < g.height; ++cy) {
    for (int cx = 0; cx < g.width; ++cx) {
      if (mask.at(g.index(cx, cy)) != 0) cells.emplace(cx, cy);
    }
  }
  return cells;
}

double sum(const std::vector<double>& p) {
  return std::accumulate(p.begin(), p.end(), 0.0);
}

TargetPrior gaussian(std::string target, Vector2d mu, double sigma, double weight = 1.0) {
  TargetPrior t;
  t.target = std::move(target);
  t.point = mu;
  t.sigma_m = sigma;
  t.weight = weight;
  return t;
}

TargetPrior uniform(std::string target, Polygon p, double weight = 1.0) {
  TargetPrior t;
  t.target = std::move(target);
  t.polygon = std::move(p);
  t.weight = weight;
  return t;
}

Polygon box(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

}  // namespace

TEST_CASE("mask of an L-shaped room on a small offset grid, worked by hand", "[rasterize][mask]") {
  // Cell centres: x = -0.75, -0.25, 0.25, ..., 2.75 (cx 0..7); y = -0.75, ..., 1.75 (cy 0..5).
  const MapGeometry g = make_grid(8, 6, 0.5, Vector2d(-1, -1));
  const Polygon l{{{-0.8, -0.8}, {1.2, -0.8}, {1.2, 0.3}, {0.1, 0.3}, {0.1, 1.6}, {-0.8, 1.6}}, {}};
  // Foot of the L: centres x in (-0.8, 1.2) -> cx 0..3, y in (-0.8, 0.3) -> cy 0..2;
  // stem: x in (-0.8, 0.1) -> cx 0..1, y in (0.3, 1.6) -> cy 3..4.
  std::set<std::pair<int, int>> expected;
  for (int cy = 0; cy <= 2; ++cy)
    for (int cx = 0; cx <= 3; ++cx) expected.emplace(cx, cy);
  for (int cy = 3; cy <= 4; ++cy)
    for (int cx = 0; cx <= 1; ++cx) expected.emplace(cx, cy);
  const auto mask = location_mask(g, location_of(l));
  REQUIRE(mask.size() == 48);
  CHECK(cells_of(g, mask) == expected);

  // The same with the ring given clockwise.
  Polygon reversed = l;
  std::reverse(reversed.outer.begin(), reversed.outer.end());
  CHECK(cells_of(g, location_mask(g, location_of(reversed))) == expected);

  // cells_inside lists them in row-major order.
  const auto cells = cells_inside(g, MultiPolygon{l});
  REQUIRE(cells.size() == 16);
  CHECK(cells.front() == Eigen::Vector2i(0, 0));
  CHECK(cells[4] == Eigen::Vector2i(0, 1));
  CHECK(cells.back() == Eigen::Vector2i(1, 4));
}

TEST_CASE("holes are left out of the mask", "[rasterize][mask]") {
  const MapGeometry g = make_grid(5, 5, 1.0, Vector2d(0, 0));
  Polygon p = box(0, 0, 4, 4);
  p.holes.push_back(Ring{{1.2, 1.2}, {1.2, 2.8}, {2.8, 2.8}, {2.8, 1.2}});
  std::set<std::pair<int, int>> expected;
  for (int cy = 0; cy < 4; ++cy)
    for (int cx = 0; cx < 4; ++cx)
      if (!((cx == 1 || cx == 2) && (cy == 1 || cy == 2))) expected.emplace(cx, cy);
  CHECK(cells_of(g, location_mask(g, location_of(p))) == expected);
}

TEST_CASE("edges through cell centres: left/bottom in, right/top out, so neighbours tile", "[rasterize][mask]") {
  const MapGeometry g = make_grid(6, 4, 1.0, Vector2d(0, 0));  // centres at 0.5, 1.5, ...
  const auto a = cells_of(g, location_mask(g, location_of(box(0.5, 0.5, 2.5, 2.5))));
  const auto b = cells_of(g, location_mask(g, location_of(box(2.5, 0.5, 4.5, 2.5))));
  CHECK(a == std::set<std::pair<int, int>>{{0, 0}, {1, 0}, {0, 1}, {1, 1}});
  CHECK(b == std::set<std::pair<int, int>>{{2, 0}, {3, 0}, {2, 1}, {3, 1}});
}

TEST_CASE("polygons partly outside the grid are clipped", "[rasterize][mask]") {
  const MapGeometry g = make_grid(4, 4, 1.0, Vector2d(0, 0));
  CHECK(cells_of(g, location_mask(g, location_of(box(-3, -3, 2, 2)))) ==
        std::set<std::pair<int, int>>{{0, 0}, {1, 0}, {0, 1}, {1, 1}});
  CHECK(cells_of(g, location_mask(g, location_of(box(10, 10, 12, 12)))).empty());
}

TEST_CASE("the mask agrees with contains() on every cell of a star with a hole", "[rasterize][mask]") {
  const MapGeometry g = make_grid(110, 83, 0.07, Vector2d(-3.3, -2.9));
  Polygon star;
  for (int k = 0; k < 22; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / 22.0;
    const double radius = (k % 2 == 0) ? 2.7 : 1.1 + 0.05 * k;
    star.outer.emplace_back(0.2 + radius * std::cos(angle), 0.1 + radius * std::sin(angle));
  }
  star.holes.push_back(Ring{{0.0, 0.0}, {0.0, 0.6}, {0.5, 0.6}, {0.5, 0.0}});
  Location l = location_of(star);
  l.area.push_back(box(3.0, 2.0, 3.5, 2.6));
  const auto mask = location_mask(g, l);
  std::size_t inside = 0;
  for (int cy = 0; cy < g.height; ++cy) {
    for (int cx = 0; cx < g.width; ++cx) {
      const bool in = contains(l.area, g.cell_center(cx, cy));
      CHECK((mask[g.index(cx, cy)] == 1) == in);
      inside += in ? 1 : 0;
    }
  }
  CHECK(inside > 1000);  // the test exercises many cells
  // And the area is right to within one cell per boundary metre.
  CHECK(std::abs(static_cast<double>(inside) * 0.07 * 0.07 - area(l.area)) <= perimeter(l.area) * 0.07);
}

TEST_CASE("invalid grids are refused", "[rasterize][errors]") {
  const Location l = location_of(box(0, 0, 1, 1));
  CHECK_THROWS_AS(location_mask(make_grid(0, 5, 1.0, Vector2d(0, 0)), l), qaview::InvalidArgument);
  CHECK_THROWS_AS(location_mask(make_grid(5, 5, 0.0, Vector2d(0, 0)), l), qaview::InvalidArgument);
  CHECK_THROWS_AS(location_mask(make_grid(5, 5, -1.0, Vector2d(0, 0)), l), qaview::InvalidArgument);
}

TEST_CASE("'any' is the uniform distribution", "[rasterize][distribution]") {
  const MapGeometry g = make_grid(10, 8, 0.5, Vector2d(0, 0));
  const auto p = target_distribution(g, SemanticMap{}, "any");
  REQUIRE(p.size() == 80);
  for (double v : p) CHECK(v == Approx(1.0 / 80.0));
  CHECK(sum(p) == Approx(1.0));
}

TEST_CASE("a Gaussian prior peaks at its cell, sums to 1 and falls off as exp(-d²/2σ²)", "[rasterize][distribution]") {
  const MapGeometry g = make_grid(40, 30, 0.25, Vector2d(-2, -1));
  SemanticMap s;
  // The centre of cell (13, 9): x = -2 + 0.25 * 13.5 = 1.375, y = -1 + 0.25 * 9.5 = 1.375.
  s.targets.push_back(gaussian("person", Vector2d(1.375, 1.375), 0.5));
  const auto p = target_distribution(g, s, "person");
  CHECK(sum(p) == Approx(1.0).epsilon(1e-12));
  const auto peak = std::max_element(p.begin(), p.end()) - p.begin();
  CHECK(peak == static_cast<std::ptrdiff_t>(g.index(13, 9)));
  const double at = p[g.index(13, 9)];
  CHECK(p[g.index(14, 9)] / at == Approx(std::exp(-0.0625 / 0.5)));
  CHECK(p[g.index(13, 7)] / at == Approx(std::exp(-0.25 / 0.5)));
  CHECK(p[g.index(12, 9)] == Approx(p[g.index(14, 9)]));
  // Truncated at 4 sigma = 2 m = 8 cells on each axis.
  CHECK(p[g.index(13 + 8, 9)] > 0.0);
  CHECK(p[g.index(13 + 9, 9)] == 0.0);
  // The value matches the discretely normalised Gaussian: at the peak 1 / (Σ_{|k|<=8} e^{-k²r²/2σ²})².
  double z = 0.0;
  for (int k = -8; k <= 8; ++k) z += std::exp(-k * k * 0.0625 / 0.5);
  CHECK(at == Approx(1.0 / (z * z)));
}

TEST_CASE("priors mix by weight, polygons are uniform over their cells", "[rasterize][distribution]") {
  const MapGeometry g = make_grid(40, 40, 0.5, Vector2d(0, 0));
  SemanticMap s;
  s.targets.push_back(gaussian("food", Vector2d(5.25, 5.25), 0.4, 3.0));
  s.targets.push_back(uniform("food", box(12, 12, 14, 13)));   // 4 x 2 = 8 cells
  s.targets.push_back(gaussian("mail", Vector2d(1, 1), 0.4));  // another target: ignored
  const auto p = target_distribution(g, s, "food");
  CHECK(sum(p) == Approx(1.0));
  double in_box = 0.0;
  for (int cy = 24; cy < 26; ++cy) {
    for (int cx = 24; cx < 28; ++cx) {
      CHECK(p[g.index(cx, cy)] == Approx(0.25 / 8.0));
      in_box += p[g.index(cx, cy)];
    }
  }
  CHECK(in_box == Approx(0.25));
  CHECK(p[g.index(23, 24)] == 0.0);
  CHECK(p[g.index(2, 2)] == 0.0);  // mail is not food
  CHECK(p[g.index(10, 10)] > p[g.index(11, 10)]);
}

TEST_CASE("mass outside the map is dropped before renormalising", "[rasterize][distribution]") {
  const MapGeometry g = make_grid(20, 20, 0.1, Vector2d(0, 0));
  SemanticMap s;
  // Centred on the map's left edge (a cell boundary): exactly half of it lies outside.
  s.targets.push_back(gaussian("person", Vector2d(0.0, 1.0), 0.2));
  s.targets.push_back(uniform("person", box(1.5, 1.5, 1.9, 1.9)));
  const auto p = target_distribution(g, s, "person");
  double polygon_mass = 0.0;
  for (int cy = 15; cy < 19; ++cy)
    for (int cx = 15; cx < 19; ++cx) polygon_mass += p[g.index(cx, cy)];
  CHECK(polygon_mass == Approx(1.0 / 1.5));
  // A polygon half outside keeps half its weight.
  SemanticMap h;
  h.targets.push_back(uniform("food", box(-1.0, 0.0, 1.0, 1.0)));
  h.targets.push_back(uniform("food", box(1.0, 1.0, 2.0, 2.0)));
  const auto q = target_distribution(g, h, "food");
  CHECK(q[g.index(5, 5)] == Approx(0.5 / 1.5 / 100.0));
  CHECK(q[g.index(15, 15)] == Approx(1.0 / 1.5 / 100.0));
}

TEST_CASE("tiny sigmas and tiny polygons still give a distribution", "[rasterize][distribution]") {
  const MapGeometry g = make_grid(10, 10, 1.0, Vector2d(0, 0));
  SemanticMap s;
  s.targets.push_back(gaussian("stapler", Vector2d(3.3, 4.6), 1e-4));
  s.targets.push_back(uniform("pen", Polygon{{{7.1, 2.1}, {7.3, 2.1}, {7.2, 2.3}}, {}}));
  const auto p = target_distribution(g, s, "stapler");
  CHECK(p[g.index(3, 4)] == Approx(1.0));
  // Far below what a double's square holds (sigma² underflows to 0): still a point mass.
  for (const double sigma : {1e-300, 5e-324}) {
    s.targets.push_back(gaussian("pin", Vector2d(6.4, 1.7), sigma));
    const auto pin = target_distribution(g, s, "pin");
    CHECK(pin[g.index(6, 1)] == 1.0);
    CHECK(sum(pin) == 1.0);
    s.targets.pop_back();
  }
  const auto q = target_distribution(g, s, "pen");
  CHECK(q[g.index(7, 2)] == 1.0);
}

TEST_CASE("distribution errors", "[rasterize][distribution][errors]") {
  const MapGeometry g = make_grid(10, 10, 1.0, Vector2d(0, 0));
  SemanticMap s;
  s.targets.push_back(gaussian("person", Vector2d(100, 100), 0.5));
  CHECK_THROWS_AS(target_distribution(g, s, "food"), qaview::InvalidArgument);    // no prior
  CHECK_THROWS_AS(target_distribution(g, s, "person"), qaview::InvalidArgument);  // all outside
  CHECK_THROWS_WITH(target_distribution(g, s, "person"), Catch::Matchers::Contains("outside the map"));
  CHECK_THROWS_AS(target_distribution(make_grid(10, 0, 1.0, Vector2d(0, 0)), s, "any"), qaview::InvalidArgument);
}

TEST_CASE("a rotated grid: a mask is exactly the cells whose centres lie in the area", "[rasterize][yaw]") {
  // A 40 x 30 grid of 0.1 m turned by 0.7 rad; an L-shaped room with a hole, given in the map frame.
  MapGeometry g = make_grid(40, 30, 0.1, Vector2d(1.0, -2.0));
  g.yaw = 0.7;
  Polygon room;
  room.outer = {{0.2, -1.0}, {2.6, -0.7}, {2.3, 0.9}, {1.1, 0.8}, {0.9, 2.2}, {-0.4, 2.0}};
  room.holes = {{{0.3, 0.4}, {0.6, 0.9}, {0.8, 0.2}}};
  normalize_orientation(room);
  const auto mask = location_mask(g, location_of(room));
  int inside = 0, mismatches = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const bool in = contains(room, g.cell_center(cx, cy));
      inside += in ? 1 : 0;
      mismatches += (mask[g.index(cx, cy)] != 0) != in ? 1 : 0;
    }
  CHECK(mismatches == 0);
  // About the room's area (4.0 m² less the hole's 0.115 m²) in 0.01 m² cells, part of it off the grid.
  CHECK(inside > 200);
  // The unrotated grid gives a different set: the rotation is not ignored.
  const auto unrotated = location_mask(g.aligned(), location_of(room));
  CHECK(unrotated != mask);
}

TEST_CASE("a rotated grid: target priors turn with it", "[rasterize][yaw]") {
  MapGeometry g = make_grid(20, 20, 0.1, Vector2d(0.0, 0.0));
  g.yaw = -1.2;
  SemanticMap s;
  TargetPrior t;
  t.target = "cup";
  t.point = g.cell_center(13, 5);
  t.sigma_m = 0.02;  // far below a cell: the mass stays on the cell under the mean
  s.targets.push_back(t);
  const auto p = target_distribution(g, s, "cup");
  CHECK(p[g.index(13, 5)] == Approx(1.0).margin(1e-9));
  // A polygon prior: uniform over the cells whose centres it holds.
  TargetPrior u;
  u.target = "box";
  const Vector2d a = g.cell_center(2, 2), b = g.cell_center(4, 2), c = g.cell_center(4, 3), d = g.cell_center(2, 3);
  const Vector2d ux = (b - a) / 2, uy = c - b;  // one cell along each grid axis
  u.polygon =
      Polygon{{a - 0.4 * ux - 0.4 * uy, b + 0.4 * ux - 0.4 * uy, c + 0.4 * ux + 0.4 * uy, d - 0.4 * ux + 0.4 * uy}, {}};
  normalize_orientation(*u.polygon);
  s.targets.push_back(u);
  const auto q = target_distribution(g, s, "box");
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const bool in = cx >= 2 && cx <= 4 && cy >= 2 && cy <= 3;
      CHECK(q[g.index(cx, cy)] == Approx(in ? 1.0 / 6 : 0.0).margin(1e-12));
    }
}

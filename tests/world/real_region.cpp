// Real-data test: the original system's CSE491 region rasterised on the geometry of the real
// 4th-floor corridor map (../shared/data/uw-cse).

#include <cmath>
#include <cstddef>

#include <catch2/catch.hpp>

#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/rasterize.hpp"
#include "qaview/world/semantic_map.hpp"
#include "test_support.hpp"

using namespace qaview::world;

namespace {

// Expected figures computed independently of qaview, with a few lines of Python over the
// vertices of CSE491-region.yaml (shoelace formula; PNPOLY at every cell centre of the
// corridor map's grid: origin (-47.5, -30.5), 0.05 m, 1280 x 1100 cells).
constexpr double kPolygonArea = 80.772365746276;         // m²
constexpr double kPolygonPerimeter = 36.18482403032689;  // m
constexpr std::size_t kIndependentCellCount = 32305;

}  // namespace

TEST_CASE("the CSE491 region's cell mask area matches its polygon area", "[real][region]") {
  const auto data = qaview::test::uw_cse();
  const Location region = load_region_yaml(data / "CSE491-region.yaml");
  CHECK(region.id == "CSE491-region");
  REQUIRE(region.area.size() == 1);
  CHECK(region.area[0].outer.size() == 8);         // the repeated closing vertex is dropped
  CHECK(signed_area(region.area[0].outer) > 0.0);  // counter-clockwise
  CHECK(area(region.area) == Approx(kPolygonArea).epsilon(1e-12));
  CHECK(perimeter(region.area) == Approx(kPolygonPerimeter).epsilon(1e-12));

  const OccupancyMap map = load_occupancy_map(data / "real-floor4_corridor.yaml");
  const MapGeometry& grid = map.geometry();
  REQUIRE(grid.width == 1280);
  REQUIRE(grid.height == 1100);
  REQUIRE(grid.resolution == 0.05);

  const auto mask = location_mask(grid, region);
  std::size_t cells = 0;
  std::size_t known = 0;
  for (int cy = 0; cy < grid.height; ++cy) {
    for (int cx = 0; cx < grid.width; ++cx) {
      if (mask[grid.index(cx, cy)] == 0) continue;
      ++cells;
      if (map.state(cx, cy) != CellState::Unknown) ++known;
    }
  }
  const double mask_area = static_cast<double>(cells) * grid.resolution * grid.resolution;
  INFO("mask cells " << cells << ", mask area " << mask_area << " m², polygon area " << area(region.area)
                     << " m², bound " << perimeter(region.area) * grid.resolution << " m²; known cells " << known);
  // Within one cell per boundary metre.
  CHECK(std::abs(mask_area - area(region.area)) <= perimeter(region.area) * grid.resolution);
  CHECK(cells == kIndependentCellCount);
  // The frames agree: the room itself was never entered by the mapping robot (its cells are
  // unknown), but the band 0.5-1.0 m south of its south wall is the mapped corridor (free).
  CHECK(known * 10 < cells);
  const double south = bounding_box(region.area).min.y();
  std::size_t band = 0;
  std::size_t band_free = 0;
  for (int cy = 0; cy < grid.height; ++cy) {
    for (int cx = 0; cx < grid.width; ++cx) {
      const Eigen::Vector2d c = grid.cell_center(cx, cy);
      if (c.y() < south - 1.0 || c.y() >= south - 0.5 || c.x() < 0.0 || c.x() >= 7.0) continue;
      ++band;
      if (map.state(cx, cy) == CellState::Free) ++band_free;
    }
  }
  INFO("corridor band: " << band_free << " free of " << band);
  CHECK(band == 1400);  // 10 rows x 140 columns
  CHECK(band_free * 2 > band);

  // It lies inside the map, and a person prior in it is a distribution mostly on it.
  SemanticMap semantics;
  semantics.locations.push_back(region);
  CHECK_NOTHROW(check_inside(semantics, grid, "CSE491-region.yaml"));
  TargetPrior person;
  person.target = "person";
  person.point = Eigen::Vector2d(4.0, 15.0);
  person.sigma_m = 1.0;
  semantics.targets.push_back(person);
  const auto p = target_distribution(grid, semantics, "person");
  double total = 0.0;
  double in_region = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    total += p[i];
    if (mask[i] != 0) in_region += p[i];
  }
  CHECK(total == Approx(1.0));
  // 4 sigma on each side of (4, 15) stays inside the polygon except near its east corner.
  CHECK(in_region > 0.95);
}

// The complete topological map: places, viewpoints, adjacency, statistics, output formats, picture.

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "office_map.hpp"
#include "qaview/core/error.hpp"
#include "qaview/topology/topology_stats.hpp"
#include "qaview/topology/topomap_builder.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/topology/topomap_render.hpp"
#include "test_support.hpp"

using namespace qaview;
using namespace qaview::topology;

namespace {

TopomapOptions quick() {
  TopomapOptions o;
  o.gibbs.sweeps = 15;
  o.gibbs.burn_in = 2;
  o.gibbs.seed = 5;
  o.id = "office";
  return o;
}

world::OccupancyMap open_map(double metres) {
  world::MapGeometry g;
  g.resolution = 0.05;
  g.width = g.height = static_cast<int>(std::lround(metres / g.resolution));
  g.origin = {0, 0};
  return world::OccupancyMap(g, world::kFreeValue);
}

Place place_at(int id, double x, double y) {
  Place p;
  p.id = id;
  p.position = {x, y};
  return p;
}

}  // namespace

TEST_CASE("a built map has places with 12 viewpoints every 30 degrees and visible adjacency") {
  const world::OccupancyMap map = test::office_map(2);
  const TopomapOptions o = quick();
  const TopomapResult r = build_topological_map(map, o);
  const TopologicalMap& t = r.map;
  CHECK(t.id == "office");
  REQUIRE(t.places.size() == r.sample.places.size());
  REQUIRE(t.places.size() > 10);
  std::set<int> view_ids;
  for (std::size_t i = 0; i < t.places.size(); ++i) {
    const Place& p = t.places[i];
    CHECK(p.id == int(i) + 1);
    const std::size_t c = r.sample.places[i];
    CHECK(p.position ==
          map.geometry().cell_center(int(c % std::size_t(map.width())), int(c / std::size_t(map.width()))));
    REQUIRE(p.views.size() == 12);
    for (std::size_t k = 0; k < 12; ++k) {
      CHECK(p.views[k].place_id == p.id);
      CHECK(p.views[k].x == p.position.x());
      CHECK(p.views[k].theta == Approx(double(k) * M_PI / 6));
      view_ids.insert(p.views[k].id);
    }
  }
  CHECK(view_ids.size() == 12 * t.places.size());
  CHECK(*view_ids.begin() == 1);
  REQUIRE(!t.edges.empty());
  for (const Edge& e : t.edges) {
    CHECK(e.a < e.b);
    const Place& a = t.places[std::size_t(e.a - 1)];
    const Place& b = t.places[std::size_t(e.b - 1)];
    CHECK(e.length_m == Approx((a.position - b.position).norm()));
    CHECK(e.length_m <= o.max_edge_length_m);
    CHECK(line_of_sight(map, a.position, b.position));
  }
  const TopologyStats s = compute_stats(t, map);
  CHECK(s.violating_places == 0);
  CHECK(s.min_nn_distance_m >= 1.0 - 1e-9);
  CHECK(s.coverage > 0.99);
  CHECK(r.timings.total_s() > 0);
}

TEST_CASE("line of sight stops at walls and unknown cells") {
  world::OccupancyMap m = open_map(4);
  for (int y = 0; y < 80; ++y) m.set_value(40, y, world::kOccupiedValue);  // wall at x in [2.0, 2.05)
  m.set_value(10, 70, world::kUnknownValue);
  CHECK(line_of_sight(m, {0.5, 0.5}, {1.9, 3.5}));
  CHECK_FALSE(line_of_sight(m, {0.5, 0.5}, {2.5, 0.6}));
  CHECK_FALSE(line_of_sight(m, {0.52, 3.2}, {0.52, 3.7}));  // through the unknown cell (10, 70)
  CHECK(line_of_sight(m, {0.3, 3.2}, {0.3, 3.7}));
  CHECK_FALSE(line_of_sight(m, {0.5, 0.5}, {5.0, 0.5}));  // leaves the map
}

TEST_CASE("statistics of hand-placed maps") {
  world::OccupancyMap m = open_map(10);
  TopologicalMap t;
  t.places = {place_at(1, 2, 2),   place_at(2, 3, 2), place_at(3, 2, 4.5),
              place_at(4, 0.1, 5), place_at(5, 7, 7), place_at(6, 7.5, 7.4)};
  const TopologyStats s = compute_stats(t, m);
  CHECK(s.places == 6);
  // NN: 1, 1, 2.5, √(1.9² + 0.5²) = 1.9647, √(0.5² + 0.4²) = 0.6403 (twice).
  CHECK(s.min_nn_distance_m == Approx(std::hypot(0.5, 0.4)));
  CHECK(s.median_nn_distance_m == Approx(1.0));
  CHECK(s.clearance_violations == 1);  // (0.1, 5): 0.1 m from the border
  CHECK(s.spacing_violations == 2);
  CHECK(s.violating_places == 3);
  CHECK(s.violation_fraction == Approx(0.5));
  // A 2 m × 2 m room with one place in the middle covers every cell farther than r from the walls.
  world::OccupancyMap room = open_map(2.1);
  TopologicalMap one;
  one.places = {place_at(1, 1.05, 1.05)};
  const TopologyStats c = compute_stats(one, room);
  // Free 42 × 42 cells, border = obstacle: d_O > 0.3 m ⇔ 6 cells from every side: 30 × 30 cells.
  CHECK(c.coverable_cells == 30 * 30);
  CHECK(c.covered_cells == 30 * 30);
  CHECK(c.coverage == 1.0);
  one.places[0].position = {3, 3};  // outside: covers nothing, violates clearance
  const TopologyStats far = compute_stats(one, room);
  CHECK(far.coverage == 0.0);
  CHECK(far.clearance_violations == 1);
  one.places[0].position = {1e300, -1e300};  // absurd but finite, as a loaded file may hold
  CHECK(compute_stats(one, room).clearance_violations == 1);
  CHECK_FALSE(line_of_sight(room, {1.0, 1.0}, {1e300, 1.0}));
  CHECK(compute_stats(TopologicalMap{}, room).places == 0);
  // No distances between fewer than two places: said, not printed as 0 m.
  CHECK(format_stats(compute_stats(TopologicalMap{}, room)).find("nearest-neighbour distance: n/a") !=
        std::string::npos);
  CHECK(format_stats(s).find("nearest-neighbour distance: min ") != std::string::npos);
  StatsOptions bad;
  bad.coverage_radius_m = -1;
  CHECK_THROWS_AS(compute_stats(one, room, bad), InvalidArgument);
  CHECK(format_stats(s).find("places: 6") != std::string::npos);
}

TEST_CASE("JSON round trip and the nav2 route GeoJSON graph") {
  TopologicalMap t = make_places(test::office_map(1).geometry(), {1000, 5000, 9000}, 4, "m");
  t.edges = {{1, 2, 1.5}, {2, 3, 2.25}};
  const TopologicalMap back = from_json(to_json(t));
  REQUIRE(back.places.size() == 3);
  CHECK(back.id == "m");
  CHECK(back.places[1].position == t.places[1].position);
  CHECK(back.places[2].views[3].theta == t.places[2].views[3].theta);
  CHECK(back.places[2].views[3].id == 12);
  REQUIRE(back.edges.size() == 2);
  CHECK(back.edges[1].length_m == 2.25);
  CHECK_THROWS_AS(from_json("{\"places\": [{\"id\": 1, \"x\": 0}]}"), FormatError);
  CHECK_THROWS_AS(from_json("{\"places\": [], \"edges\": [{\"a\": 1, \"b\": 2, \"length\": 1}]}"), FormatError);

  const auto g = nlohmann::json::parse(to_route_geojson(t));
  CHECK(g["type"] == "FeatureCollection");
  CHECK(g["frame"] == "map");
  const auto& f = g["features"];
  REQUIRE(f.size() == 3 + 2 * 2);
  std::set<int> ids;
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(f[i]["geometry"]["type"] == "Point");
    CHECK(f[i]["properties"]["id"] == t.places[i].id);
    CHECK(f[i]["geometry"]["coordinates"][0].get<double>() == t.places[i].position.x());
    CHECK(f[i]["geometry"]["coordinates"][1].get<double>() == t.places[i].position.y());
    ids.insert(f[i]["properties"]["id"].get<int>());
  }
  // Each undirected edge becomes two directed MultiLineString edges.
  CHECK(f[3]["geometry"]["type"] == "MultiLineString");
  CHECK(f[3]["properties"]["startid"] == 1);
  CHECK(f[3]["properties"]["endid"] == 2);
  CHECK(f[4]["properties"]["startid"] == 2);
  CHECK(f[4]["properties"]["endid"] == 1);
  CHECK(f[3]["properties"]["cost"].get<double>() == 1.5);
  CHECK(f[3]["geometry"]["coordinates"][0][1][0].get<double>() == t.places[1].position.x());
  for (std::size_t i = 3; i < f.size(); ++i) ids.insert(f[i]["properties"]["id"].get<int>());
  CHECK(ids.size() == f.size());  // node and edge ids are all distinct

  test::TempDir dir;
  save_topological_map_json(t, dir / "t.json");
  save_route_geojson(t, dir / "t.geojson");
  CHECK(std::filesystem::file_size(dir / "t.json") > 0);
  CHECK(std::filesystem::file_size(dir / "t.geojson") > 0);
}

TEST_CASE("the picture shows the goodness, the obstacles and the places") {
  const world::OccupancyMap map = test::office_map(1);
  const TopomapResult r = build_topological_map(map, quick());
  RenderOptions ro;
  ro.scale = 2;
  const render::Image img = render_topology(map, r.potentials, r.map, &r.fields, ro);
  CHECK(img.width() == 2 * map.width());
  CHECK(img.height() == 2 * map.height());
  CHECK(img.at(2 * 5, 2 * (map.height() - 1 - 5)) == render::Rgb{0, 0, 0});  // the outer wall
  CHECK(img.at(0, 0) == render::Rgb{160, 160, 160});                         // unknown
  const Place& p = r.map.places.front();
  const Eigen::Vector2d q = (p.position - map.geometry().origin) / map.resolution();
  CHECK(img.at(int(q.x() * 2), int((map.height() - q.y()) * 2)) == render::Rgb{230, 20, 20});
  ro.scale = 0;
  CHECK_THROWS_AS(render_topology(map, r.potentials, r.map, nullptr, ro), InvalidArgument);
}

TEST_CASE("builder options are validated and a cancelled build throws") {
  const world::OccupancyMap map = test::office_map(1);
  TopomapOptions o = quick();
  o.views_per_place = 0;
  try {
    build_topological_map(map, o);
    FAIL("no exception");
  } catch (const InvalidArgument& e) {
    CHECK(e.parameter() == "TopomapOptions::views_per_place");
  }
  o = quick();
  o.gibbs.sweeps = -3;
  CHECK_THROWS_AS(build_topological_map(map, o), InvalidArgument);
  std::atomic<bool> cancel{true};
  Progress p;
  p.cancel = &cancel;
  CHECK_THROWS_AS(build_topological_map(map, quick(), p), Cancelled);
}

TEST_CASE("a rotated map: places at the rotated cell centres, views and sight lines turn with it") {
  world::MapGeometry g;
  g.resolution = 0.1;
  g.width = 30;
  g.height = 20;
  g.origin = {5.0, -1.0};
  g.yaw = 0.6;
  world::OccupancyMap m(g, world::kFreeValue);
  for (int cy = 0; cy < 20; ++cy) m.set_value(15, cy, world::kOccupiedValue);  // a wall across the grid's x
  m.set_value(15, 10, world::kFreeValue);                                      // with a one-cell gap
  const TopologicalMap t = make_places(g, {g.index(3, 4)}, 4, "r");
  REQUIRE(t.places.size() == 1);
  CHECK((t.places[0].position - g.cell_center(3, 4)).norm() < 1e-12);
  for (int k = 0; k < 4; ++k) CHECK(t.places[0].views[k].theta == Approx(0.6 + k * M_PI / 2));
  // Sight across the wall only through the gap, along the grid's rows.
  CHECK(line_of_sight(m, g.cell_center(5, 10), g.cell_center(25, 10)));
  CHECK_FALSE(line_of_sight(m, g.cell_center(5, 5), g.cell_center(25, 5)));
  CHECK(line_of_sight(m, g.cell_center(5, 5), g.cell_center(12, 15)));
  // The same points without the rotation would fall elsewhere: map-frame (5.55, -0.45) is in
  // cell (5, 5) of the unrotated grid but in another cell of the rotated one.
  CHECK(g.world_to_cell({5.55, -0.45}) != Eigen::Vector2i(5, 5));
}

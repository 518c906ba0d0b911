// IMDF import (issue #14): a small IMDF archive written here from a plan in map-frame metres
// (holes, a multi-polygon, a unit without a name, a unit of another level, an opening, fixtures),
// converted back through an anchor, lines up with an occupancy map generated from the same plan.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>

#include <Eigen/Geometry>

#include "qaview/core/error.hpp"
#include "qaview/world/imdf.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/rasterize.hpp"
#include "test_support.hpp"

using namespace qaview;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// The plan's map frame relative to east / north: its x axis 20 degrees counter-clockwise from
// east, its origin at kOrigin (WGS84, near the UW CSE building).
constexpr double kRotationDeg = 20.0;
const world::GeoPoint kOrigin{-122.305700, 47.653500};

/// Map-frame metres to WGS84 with the local radii of curvature of the WGS84 ellipsoid at kOrigin
/// (independent of PROJ; over 30 m the error is below 0.1 mm).
world::GeoPoint to_wgs84(const Eigen::Vector2d& m) {
  const double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double phi = kOrigin.lat_deg * M_PI / 180, s2 = std::sin(phi) * std::sin(phi);
  const double meridian = a * (1 - e2) / std::pow(1 - e2 * s2, 1.5), normal = a / std::sqrt(1 - e2 * s2);
  const Eigen::Vector2d en = Eigen::Rotation2Dd(kRotationDeg * M_PI / 180) * m;  // east, north
  return {kOrigin.lon_deg + en.x() / (normal * std::cos(phi)) * 180 / M_PI,
          kOrigin.lat_deg + en.y() / meridian * 180 / M_PI};
}

json position(const Eigen::Vector2d& m) {
  const auto g = to_wgs84(m);
  return json::array({g.lon_deg, g.lat_deg});
}

/// A closed ring of a box, counter-clockwise.
json box_ring(double x0, double y0, double x1, double y1) {
  return json::array(
      {position({x0, y0}), position({x1, y0}), position({x1, y1}), position({x0, y1}), position({x0, y0})});
}

json feature(const std::string& id, const std::string& type, json geometry, json properties) {
  return {{"type", "Feature"},
          {"id", id},
          {"feature_type", type},
          {"geometry", std::move(geometry)},
          {"properties", std::move(properties)}};
}

json polygon(const std::vector<json>& rings) {
  json coordinates = json::array();
  for (const auto& r : rings) coordinates.push_back(r);
  return {{"type", "Polygon"}, {"coordinates", coordinates}};
}

// A vector, not a json: `{feature(...)}` with one feature would be a copy of it for one compiler
// and a one-element array for another.
void write_collection(const fs::path& path, const std::vector<json>& features) {
  std::ofstream(path) << json{{"type", "FeatureCollection"}, {"features", json(features)}}.dump(1);
}

// The plan (map metres): a 20 m x 10 m floor of level L1.
//   room 101 [0, 8] x [0, 6] ("Room 101", also "Mike's office"), an office
//   atrium [8, 20] x [0, 6] with a courtyard hole [12, 16] x [2, 4]
//   storage: two pieces [0, 4] x [6, 10] and [16, 20] x [6, 10]
//   a walkway [4, 16] x [6, 10] without a name
// A door between room 101 and the atrium at x = 8, y 2.5..3.5; a desk [1, 2] x [1, 2] in room
// 101; a wall fixture [8, 8.2] x [4, 6]. Level L2 has one unit, skipped.
const char* const kL1 = "11111111-1111-4111-8111-111111111111";
const char* const kL2 = "22222222-2222-4222-8222-222222222222";

void write_archive(const fs::path& dir) {
  write_collection(
      dir / "level.geojson",
      {feature(kL1, "level", polygon({box_ring(0, 0, 20, 10)}), {{"ordinal", 0}, {"name", {{"en", "Ground"}}}}),
       feature(kL2, "level", polygon({box_ring(0, 0, 20, 10)}), {{"ordinal", 1}, {"name", {{"en", "First"}}}})});
  write_collection(
      dir / "unit.geojson",
      {feature("u-101", "unit", polygon({box_ring(0, 0, 8, 6)}),
               {{"category", "office"},
                {"level_id", kL1},
                {"name", {{"en", "Room 101"}}},
                {"alt_name", {{"en", "Mike's office"}}}}),
       feature("u-atrium", "unit", polygon({box_ring(8, 0, 20, 6), box_ring(12, 2, 16, 4)}),
               {{"category", "lobby"}, {"level_id", kL1}, {"name", {{"en", "Atrium"}, {"fr", "Atrium nord"}}}}),
       feature("u-storage", "unit",
               {{"type", "MultiPolygon"},
                {"coordinates",
                 json::array({json::array({box_ring(0, 6, 4, 10)}), json::array({box_ring(16, 6, 20, 10)})})}},
               {{"category", "storage"}, {"level_id", kL1}, {"name", {{"en", "Storage"}}}}),
       feature("u-walk", "unit", polygon({box_ring(4, 6, 16, 10)}),
               {{"category", "walkway"}, {"level_id", kL1}, {"name", nullptr}}),
       feature("u-201", "unit", polygon({box_ring(0, 0, 8, 6)}),
               {{"category", "office"}, {"level_id", kL2}, {"name", {{"en", "Room 201"}}}})});
  write_collection(
      dir / "opening.geojson",
      {feature("o-1", "opening",
               {{"type", "LineString"}, {"coordinates", json::array({position({8, 2.5}), position({8, 3.5})})}},
               {{"category", "pedestrian"}, {"level_id", kL1}})});
  write_collection(
      dir / "fixture.geojson",
      {feature("f-desk", "fixture", polygon({box_ring(1, 1, 2, 2)}), {{"category", "desk"}, {"level_id", kL1}}),
       feature("f-wall", "fixture", polygon({box_ring(8, 4, 8.2, 6)}), {{"category", "wall"}, {"level_id", kL1}})});
}

/// The anchor: three corners of the floor.
world::ImdfAnchor corner_anchor() {
  world::ImdfAnchor a;
  for (const Eigen::Vector2d& m : {Eigen::Vector2d(0, 0), Eigen::Vector2d(20, 0), Eigen::Vector2d(20, 10)})
    a.pairs.push_back({m, to_wgs84(m)});
  return a;
}

/// Which plan room holds map point p ("" for none: walls, the courtyard, outside).
std::string plan_room(const Eigen::Vector2d& p) {
  const auto in = [&](double x0, double y0, double x1, double y1) {
    return p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1;
  };
  if (in(0, 0, 8, 6)) return "room_101";
  if (in(8, 0, 20, 6) && !in(12, 2, 16, 4)) return "atrium";
  if (in(0, 6, 4, 10) || in(16, 6, 20, 10)) return "storage";
  if (in(4, 6, 16, 10)) return "walkway";
  return "";
}

}  // namespace

TEST_CASE("IMDF level: units, openings and fixtures in the map frame, lined up with a map of the same plan") {
  const test::TempDir dir;
  write_archive(dir.path());
  const world::ImdfImport r = world::import_imdf(dir.path(), kL1, corner_anchor());
  CHECK(r.fit.max_residual_m < 1e-3);
  CHECK(r.fit.scale == Approx(1.0).margin(1e-5));
  CHECK(r.fit.rotation_rad == Approx(-kRotationDeg * M_PI / 180).margin(1e-6));
  CHECK(r.stats.units == 4);
  CHECK(r.stats.unnamed_units == 1);
  CHECK(r.stats.openings == 1);
  CHECK(r.stats.fixtures == 2);
  CHECK(r.stats.other_levels == 1);

  // Locations: symbols from the names (the unnamed walkway by its category), names and categories.
  REQUIRE(r.map.locations.size() == 4);
  const world::Location* room = r.map.find_location("room_101");
  REQUIRE(room);
  CHECK(room->names == std::vector<std::string>{"Room 101", "Mike's office"});
  CHECK(room->category == "office");
  REQUIRE(r.map.find_location("atrium"));
  CHECK(r.map.find_location("atrium")->names == std::vector<std::string>{"Atrium", "Atrium nord"});
  REQUIRE(r.map.find_location("atrium")->area.size() == 1);
  CHECK(r.map.find_location("atrium")->area[0].holes.size() == 1);
  REQUIRE(r.map.find_location("storage"));
  CHECK(r.map.find_location("storage")->area.size() == 2);
  REQUIRE(r.map.find_location("walkway"));
  CHECK(r.map.find_location("walkway")->names.empty());
  CHECK_FALSE(r.map.find_location("room_201"));
  // Corners land where the plan has them (to a millimetre).
  double corner_gap = 1.0;
  for (const auto& v : room->area[0].outer)
    for (const Eigen::Vector2d& c :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(8, 0), Eigen::Vector2d(8, 6), Eigen::Vector2d(0, 6)})
      corner_gap = std::min(corner_gap, (v - c).norm());
  CHECK(corner_gap < 1e-3);

  // Structures: the opening an open door, the desk furniture of class desk, the wall fixture a wall.
  std::size_t doors = 0, desks = 0, walls = 0;
  for (const auto& s : r.map.structures) {
    doors += s.kind == world::StructureKind::Door && s.open && s.line && s.line->size() == 2;
    desks += s.kind == world::StructureKind::Furniture && s.object_class == "desk" && s.polygon.has_value();
    walls += s.kind == world::StructureKind::Wall && s.polygon.has_value();
  }
  CHECK(doors == 1);
  CHECK(desks == 1);
  CHECK(walls == 1);

  // A map generated from the same plan (0.05 m cells, rotated by 0.3 rad, room walls occupied):
  // the converted rooms' cells are exactly the plan's.
  world::MapGeometry g;
  g.resolution = 0.05;
  g.width = 480;
  g.height = 360;
  g.yaw = 0.3;
  g.origin = Eigen::Rotation2Dd(0.3) * Eigen::Vector2d(-1.0, -7.0);  // the plan lies inside the turned grid
  std::size_t checked = 0, mismatched = 0;
  std::map<std::string, std::vector<std::uint8_t>> masks;
  for (const auto& l : r.map.locations) masks[l.id] = world::location_mask(g, l);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Eigen::Vector2d c = g.cell_center(cx, cy);
      const std::string want = plan_room(c);
      // Cells within half a cell of a room boundary are rasterised either way: not judged.
      bool near_edge = false;
      for (const double d : {-0.036, 0.036})
        near_edge = near_edge || plan_room(c + Eigen::Vector2d(d, 0)) != want ||
                    plan_room(c + Eigen::Vector2d(0, d)) != want || plan_room(c + Eigen::Vector2d(d, d)) != want ||
                    plan_room(c + Eigen::Vector2d(d, -d)) != want;
      if (near_edge) continue;
      ++checked;
      for (const auto& [id, mask] : masks) mismatched += (mask[g.index(cx, cy)] != 0) != (id == want);
    }
  CHECK(checked > 40000u);
  CHECK(mismatched == 0);

  // The knowledge base's location rows read back by the CSV importer.
  const std::string csv = world::format_locations_csv(r.locations);
  CHECK_THAT(csv, Catch::StartsWith("symbol,category,names\n"));
  {
    std::ofstream(dir / "locations.csv") << csv;
    std::ofstream(dir / "people.csv") << "name,aliases,office\nMike Chung,Mike,room_101\n";
    std::ofstream(dir / "targets.csv") << "symbol,kind,names\nperson,person,person\n";
  }
  const auto kb = world::read_knowledge_base_csv(dir / "people.csv", dir / "locations.csv", dir / "targets.csv");
  CHECK(kb.locations.size() == 4);
}

TEST_CASE("IMDF anchor: the georeference form gives the same map as the pairs") {
  const test::TempDir dir;
  write_archive(dir.path());
  {
    std::ofstream a(dir / "anchor.yaml");
    a.precision(12);
    a << "origin:\n  wgs84: [" << kOrigin.lon_deg << ", " << kOrigin.lat_deg
      << "]\n  map: [0, 0]\nrotation_deg: " << kRotationDeg << "\n";
  }
  const world::ImdfAnchor geo = world::load_imdf_anchor(dir / "anchor.yaml");
  CHECK(geo.georeferenced);
  const auto a = world::import_imdf(dir.path(), kL1, geo);
  const auto b = world::import_imdf(dir.path(), kL1, corner_anchor());
  REQUIRE(a.map.locations.size() == b.map.locations.size());
  double gap = 0;
  for (std::size_t i = 0; i < a.map.locations.size(); ++i)
    for (std::size_t k = 0; k < a.map.locations[i].area[0].outer.size(); ++k)
      gap = std::max(gap, (a.map.locations[i].area[0].outer[k] - b.map.locations[i].area[0].outer[k]).norm());
  CHECK(gap < 1e-3);
}

TEST_CASE("IMDF bad input: typed errors naming the file and the field") {
  const test::TempDir dir;
  write_archive(dir.path());
  const auto error_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  // A level the archive does not hold.
  CHECK_THAT(error_of([&] { world::import_imdf(dir.path(), "no-such-level", corner_anchor()); }),
             Catch::Contains("level.geojson") && Catch::Contains("no level with id 'no-such-level'"));
  // A feature of a level that level.geojson does not hold.
  {
    std::ifstream in(dir / "fixture.geojson");
    json doc = json::parse(in);
    doc["features"][1]["properties"]["level_id"] = "33333333-3333-4333-8333-333333333333";
    std::ofstream(dir / "fixture.geojson") << doc.dump();
  }
  CHECK_THAT(error_of([&] { world::import_imdf(dir.path(), kL1, corner_anchor()); }),
             Catch::Contains("fixture.geojson") && Catch::Contains("features[1] (id 'f-wall')") &&
                 Catch::Contains("properties.level_id") && Catch::Contains("is not a level of"));
  // No level.geojson.
  fs::remove(dir / "level.geojson");
  CHECK_THROWS_AS(world::import_imdf(dir.path(), kL1, corner_anchor()), IoError);
  CHECK_THAT(error_of([&] { world::import_imdf(dir.path(), kL1, corner_anchor()); }), Catch::Contains("level.geojson"));

  // Anchors: one pair; a wrong pair (residual over max_residual_m); unknown keys.
  {
    std::ofstream(dir / "one.yaml") << "pairs:\n  - map: [0, 0]\n    wgs84: [-122.3057, 47.6535]\n";
    std::ofstream(dir / "bad-key.yaml") << "pairs: []\nscale: 2\n";
  }
  CHECK_THAT(error_of([&] { world::load_imdf_anchor(dir / "one.yaml"); }),
             Catch::Contains("one.yaml") && Catch::Contains("pairs") && Catch::Contains("at least 2"));
  CHECK_THAT(error_of([&] { world::load_imdf_anchor(dir / "bad-key.yaml"); }),
             Catch::Contains("bad-key.yaml") && Catch::Contains("scale"));
  world::ImdfAnchor wrong = corner_anchor();
  wrong.pairs[2].map += Eigen::Vector2d(1.0, 0.0);  // a metre off
  wrong.source = "wrong.yaml";
  CHECK_THAT(error_of([&] { world::fit_anchor(wrong); }),
             Catch::Contains("wrong.yaml") && Catch::Contains("pairs[") && Catch::Contains("max_residual_m"));
  wrong.max_residual_m = 2.0;  // accepted with a larger threshold, and the residual is reported
  CHECK(world::fit_anchor(wrong).max_residual_m > 0.25);
  world::ImdfAnchor same = corner_anchor();
  same.pairs[1] = same.pairs[0];
  same.pairs.pop_back();
  CHECK_THAT(error_of([&] { world::fit_anchor(same); }), Catch::Contains("coincide"));
}

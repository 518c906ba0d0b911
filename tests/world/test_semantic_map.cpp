// Tests of the GeoJSON semantic map (MS): parsing, validation errors, orientation, holes,
// round trip, the region YAML and check_inside.

#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "qaview/core/error.hpp"
#include "qaview/world/semantic_map.hpp"
#include "test_support.hpp"

using namespace qaview::world;
using Catch::Matchers::Contains;
using Eigen::Vector2d;

namespace {

const char* const kSquare = R"({"type": "Polygon", "coordinates": [[[0,0],[4,0],[4,4],[0,4],[0,0]]]})";

std::string feature(const std::string& properties, const std::string& geometry) {
  return R"({"type": "Feature", "properties": {)" + properties + R"(}, "geometry": )" + geometry + "}";
}

std::string collection(const std::vector<std::string>& features) {
  std::string text = R"({"type": "FeatureCollection", "frame": "map", "features": [)";
  for (std::size_t i = 0; i < features.size(); ++i) text += (i ? ", " : "") + features[i];
  return text + "]}";
}

std::string polygon(const std::string& rings) {
  return R"({"type": "Polygon", "coordinates": [)" + rings + "]}";
}

/// A valid first feature, so that the feature under test is features[1].
std::string first() {
  return feature(R"("kind": "location", "id": "hall")", kSquare);
}

/// Parses `text` as `floor.geojson` and requires a FormatError whose message holds every fragment.
void require_error(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    (void)parse_semantic_map(text, "floor.geojson");
    FAIL("no error for: " << text);
  } catch (const qaview::FormatError& e) {
    CHECK(e.path() == "floor.geojson");
    CHECK_THAT(e.what(), Contains("floor.geojson"));
    for (const std::string& f : fragments) CHECK_THAT(e.what(), Contains(f));
  }
}

/// The feature under test is features[1]; its message must name it (and its id when given).
void require_feature_error(const std::string& bad, const std::vector<std::string>& fragments) {
  std::vector<std::string> all = fragments;
  all.emplace_back("features[1]");
  require_error(collection({first(), bad}), all);
}

}  // namespace

TEST_CASE("a full semantic map parses with its properties and defaults", "[semantic_map]") {
  const std::string text = collection({
      feature(R"("kind": "location", "id": "cse101", "names": ["Mike's office", "room 101"], "category": "office")",
              kSquare),
      feature(R"("kind": "location", "id": "lab", "accessible": false)",
              R"({"type": "MultiPolygon", "coordinates": [[[[10,0],[12,0],[12,2],[10,2],[10,0]]],
                                                           [[[20,0],[22,0],[22,2],[20,2],[20,0]]]]})"),
      feature(R"("kind": "target", "target": "person", "sigma_m": 0.3, "weight": 2)",
              R"({"type": "Point", "coordinates": [1.5, 2.5]})"),
      feature(R"("kind": "target", "target": "food")", kSquare),
      feature(R"("kind": "target", "target": "person")", R"({"type": "Point", "coordinates": [3, 3, 0.0]})"),
      feature(R"("kind": "structure", "structure": "door", "state": "closed", "id": "d1")",
              R"({"type": "LineString", "coordinates": [[4,1],[4,2]]})"),
      feature(R"("kind": "structure", "structure": "furniture", "class": "desk", "height_m": 0.75)", kSquare),
      feature(R"("kind": "structure", "structure": "door")", R"({"type": "LineString", "coordinates": [[0,1],[0,2]]})"),
      feature(R"("kind": "structure", "structure": "wall")",
              R"({"type": "LineString", "coordinates": [[0,0],[0,0],[9,0]]})"),
  });
  const SemanticMap map = parse_semantic_map(text);
  REQUIRE(map.locations.size() == 2);
  REQUIRE(map.targets.size() == 3);
  REQUIRE(map.structures.size() == 4);

  const Location& office = map.locations[0];
  CHECK(office.id == "cse101");
  CHECK(office.names == std::vector<std::string>{"Mike's office", "room 101"});
  CHECK(office.category == "office");
  CHECK(office.accessible);
  REQUIRE(office.area.size() == 1);
  CHECK(office.area[0].outer.size() == 4);  // closing vertex dropped
  CHECK(area(office.area) == 16.0);

  const Location& lab = map.locations[1];
  CHECK_FALSE(lab.accessible);
  CHECK(lab.names.empty());
  CHECK(lab.category.empty());
  CHECK(lab.area.size() == 2);
  CHECK(area(lab.area) == 8.0);

  CHECK(map.targets[0].target == "person");
  REQUIRE(map.targets[0].point);
  CHECK(*map.targets[0].point == Vector2d(1.5, 2.5));
  CHECK(map.targets[0].sigma_m == 0.3);
  CHECK(map.targets[0].weight == 2.0);
  CHECK(map.targets[1].polygon);
  CHECK_FALSE(map.targets[1].point);
  CHECK(map.targets[1].weight == 1.0);             // default
  CHECK(map.targets[2].sigma_m == 0.5);            // default
  CHECK(*map.targets[2].point == Vector2d(3, 3));  // z ignored

  CHECK(map.structures[0].kind == StructureKind::Door);
  CHECK_FALSE(map.structures[0].open);
  CHECK(map.structures[0].id == "d1");
  CHECK(map.structures[1].kind == StructureKind::Furniture);
  CHECK(map.structures[1].object_class == "desk");
  CHECK(map.structures[1].height_m == 0.75);
  CHECK(map.structures[2].open);  // doors default to open
  CHECK_FALSE(map.structures[2].height_m);
  CHECK(map.structures[3].line->size() == 2);  // repeated vertex dropped

  CHECK(map.find_location("lab") == &map.locations[1]);
  CHECK(map.find_location("nowhere") == nullptr);
  CHECK(map.target_symbols() == std::vector<std::string>{"food", "person"});
}

TEST_CASE("the feature's GeoJSON id is the symbol when properties.id is absent", "[semantic_map]") {
  const std::string text = R"({"type": "FeatureCollection", "frame": "map", "features": [
      {"type": "Feature", "id": "cse102", "properties": {"kind": "location"}, "geometry": )" +
                           std::string(kSquare) + R"(},
      {"type": "Feature", "id": 7, "properties": {"kind": "structure", "structure": "wall"},
       "geometry": {"type": "LineString", "coordinates": [[0,0],[1,0]]}}]})";
  const SemanticMap map = parse_semantic_map(text);
  CHECK(map.locations.at(0).id == "cse102");
  CHECK(map.structures.at(0).id == "7");
}

TEST_CASE("rings of either orientation are normalised to outer CCW, holes CW", "[semantic_map]") {
  // Outer ring clockwise, hole counter-clockwise: the reverse of the normal form.
  const std::string text =
      collection({feature(R"("kind": "location", "id": "room")",
                          polygon(R"([[0,0],[0,10],[10,10],[10,0],[0,0]], [[2,2],[4,2],[4,4],[2,4],[2,2]])"))});
  const SemanticMap map = parse_semantic_map(text);
  const Polygon& p = map.locations.at(0).area.at(0);
  CHECK(signed_area(p.outer) == 100.0);
  REQUIRE(p.holes.size() == 1);
  CHECK(signed_area(p.holes[0]) == -4.0);
  // The first vertex is kept; the others are reversed.
  CHECK(p.outer == Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  CHECK(p.holes[0] == Ring{{2, 2}, {2, 4}, {4, 4}, {4, 2}});

  // Already-normal input is left as it is.
  const std::string normal =
      collection({feature(R"("kind": "location", "id": "room")",
                          polygon(R"([[0,0],[10,0],[10,10],[0,10],[0,0]], [[2,2],[2,4],[4,4],[4,2],[2,2]])"))});
  CHECK(parse_semantic_map(normal).locations.at(0).area.at(0) == p);
}

TEST_CASE("holes are subtracted from the area and from contains()", "[semantic_map]") {
  const std::string text = collection({feature(
      R"("kind": "location", "id": "atrium")",
      polygon(
          R"([[0,0],[10,0],[10,6],[0,6],[0,0]], [[1,1],[3,1],[3,3],[1,3],[1,1]], [[6,1],[9,1],[9,5],[6,5],[6,1]])"))});
  const Location l = parse_semantic_map(text).locations.at(0);
  CHECK(area(l.area) == 60.0 - 4.0 - 12.0);
  CHECK(perimeter(l.area) == 32.0 + 8.0 + 14.0);
  CHECK(contains(l.area, Vector2d(5, 3)));
  CHECK_FALSE(contains(l.area, Vector2d(2, 2)));    // in hole 0
  CHECK_FALSE(contains(l.area, Vector2d(7.5, 3)));  // in hole 1
  CHECK_FALSE(contains(l.area, Vector2d(11, 3)));   // outside
}

TEST_CASE("document-level errors name the file and the member", "[semantic_map][errors]") {
  require_error("{", {"invalid JSON", "byte"});
  require_error("[1, 2]", {"FeatureCollection"});
  require_error(R"({"type": "Feature", "frame": "map", "features": []})", {"type", "FeatureCollection"});
  require_error(R"({"type": "FeatureCollection", "features": []})", {"frame", "missing", "WGS84"});
  require_error(R"({"type": "FeatureCollection", "frame": "wgs84", "features": []})", {"frame", "must be \"map\""});
  require_error(R"({"type": "FeatureCollection", "frame": "map"})", {"features"});
  require_error(R"({"type": "FeatureCollection", "frame": "map", "features": {}})", {"features", "not an array"});
  // JSON cannot hold NaN or infinity: such literals, and numbers that overflow a double, are JSON errors.
  require_error(
      collection({feature(R"("kind": "target", "target": "x")", R"({"type": "Point", "coordinates": [NaN, 0]})")}),
      {"invalid JSON"});
  require_error(
      collection({feature(R"("kind": "target", "target": "x")", R"({"type": "Point", "coordinates": [1e400, 0]})")}),
      {"invalid JSON"});
  CHECK(parse_semantic_map(R"({"type": "FeatureCollection", "frame": "map", "features": []})").locations.empty());
}

TEST_CASE("feature errors name features[i] and the feature id", "[semantic_map][errors]") {
  SECTION("self-intersecting polygon") {
    require_feature_error(feature(R"("kind": "location", "id": "bowtie")", polygon("[[0,0],[4,4],[4,0],[0,4],[0,0]]")),
                          {"id 'bowtie'", "self-intersects"});
  }
  SECTION("self-intersecting hole") {
    require_feature_error(feature(R"("kind": "location", "id": "room")",
                                  polygon("[[0,0],[9,0],[9,9],[0,9],[0,0]], [[1,1],[3,3],[3,1],[1,3],[1,1]]")),
                          {"id 'room'", "hole 0", "self-intersects"});
  }
  SECTION("unknown geometry type") {
    require_feature_error(
        feature(R"("kind": "location", "id": "round")", R"({"type": "Circle", "coordinates": [0, 0]})"),
        {"id 'round'", "unknown geometry type 'Circle'"});
  }
  SECTION("geometry type not allowed for the kind") {
    require_feature_error(
        feature(R"("kind": "location", "id": "line")", R"({"type": "LineString", "coordinates": [[0,0],[1,1]]})"),
        {"id 'line'", "Polygon or MultiPolygon"});
    require_feature_error(
        feature(R"("kind": "structure", "structure": "wall")", R"({"type": "Point", "coordinates": [0,0]})"),
        {"LineString or Polygon"});
  }
  SECTION("unknown or missing kind") {
    require_feature_error(feature(R"("kind": "room", "id": "r1")", kSquare), {"id 'r1'", "unknown kind 'room'"});
    require_feature_error(feature(R"("id": "r2")", kSquare), {"id 'r2'", "properties.kind", "missing"});
  }
  SECTION("fewer than 3 distinct vertices") {
    require_feature_error(feature(R"("kind": "location", "id": "thin")", polygon("[[0,0],[1,0],[1,0],[0,0]]")),
                          {"id 'thin'", "3 distinct vertices"});
    require_feature_error(feature(R"("kind": "location", "id": "short")", polygon("[[0,0],[1,0],[0,0]]")),
                          {"id 'short'", "at least 4 positions"});
  }
  SECTION("collinear ring") {
    require_feature_error(feature(R"("kind": "location", "id": "flat")", polygon("[[0,0],[1,0],[2,0],[0,0]]")),
                          {"id 'flat'", "zero area"});
  }
  SECTION("ring not closed") {
    require_feature_error(feature(R"("kind": "location", "id": "open")", polygon("[[0,0],[1,0],[1,1],[0,1]]")),
                          {"id 'open'", "not closed"});
  }
  SECTION("hole outside, crossing, overlapping or inside another hole") {
    const std::string outer = "[[0,0],[10,0],[10,10],[0,10],[0,0]]";
    require_feature_error(
        feature(R"("kind": "location", "id": "h1")", polygon(outer + ", [[20,20],[21,20],[21,21],[20,20]]")),
        {"id 'h1'", "hole 0 lies outside"});
    require_feature_error(
        feature(R"("kind": "location", "id": "h2")", polygon(outer + ", [[8,8],[12,8],[12,9],[8,8]]")),
        {"id 'h2'", "hole 0 touches or crosses the outer ring"});
    require_feature_error(
        feature(R"("kind": "location", "id": "h3")",
                polygon(outer + ", [[1,1],[5,1],[5,5],[1,5],[1,1]], [[4,4],[6,4],[6,6],[4,6],[4,4]]")),
        {"id 'h3'", "hole 1 touches or crosses hole 0"});
    require_feature_error(
        feature(R"("kind": "location", "id": "h4")",
                polygon(outer + ", [[1,1],[8,1],[8,8],[1,8],[1,1]], [[3,3],[4,3],[4,4],[3,4],[3,3]]")),
        {"id 'h4'", "hole 1 lies inside hole 0"});
  }
  SECTION("overlapping polygons of a MultiPolygon") {
    require_feature_error(feature(R"("kind": "location", "id": "mp")",
                                  R"({"type": "MultiPolygon", "coordinates": [[[[0,0],[4,0],[4,4],[0,4],[0,0]]],
                                                                               [[[1,1],[2,1],[2,2],[1,2],[1,1]]]]})"),
                          {"id 'mp'", "polygons 0 and 1 overlap"});
    require_feature_error(feature(R"("kind": "location", "id": "mp2")",
                                  R"({"type": "MultiPolygon", "coordinates": [[[[0,0],[4,0],[4,4],[0,4],[0,0]]],
                                                                               [[[4,0],[8,0],[8,4],[4,4],[4,0]]]]})"),
                          {"id 'mp2'", "touch or overlap"});
  }
  SECTION("absurd, non-number and malformed coordinates") {
    require_feature_error(feature(R"("kind": "location", "id": "far")", polygon("[[0,0],[1e300,0],[1,1],[0,0]]")),
                          {"id 'far'", "coordinates[0][1]", "exceeds"});
    require_feature_error(feature(R"("kind": "location", "id": "str")", polygon(R"([[0,0],["1",0],[1,1],[0,0]])")),
                          {"id 'str'", "not a number"});
    require_feature_error(feature(R"("kind": "target", "target": "t")", R"({"type": "Point", "coordinates": [1]})"),
                          {"position must be an array"});
    require_feature_error(
        feature(R"("kind": "target", "target": "t")", R"({"type": "Point", "coordinates": [1, 2, 3, 4]})"),
        {"position must be an array"});
    require_feature_error(feature(R"("kind": "target", "target": "t")", R"({"type": "Point"})"),
                          {"coordinates: missing"});
  }
  SECTION("location ids") {
    require_feature_error(feature(R"("kind": "location", "id": "hall")", kSquare),
                          {"duplicate location id 'hall'", "features[0]"});
    require_feature_error(feature(R"("kind": "location")", kSquare), {"needs a non-empty id"});
    require_feature_error(feature(R"("kind": "location", "id": 5)", kSquare), {"properties.id", "must be a string"});
    require_feature_error(feature(R"("kind": "location", "id": "n", "names": "one")", kSquare), {"id 'n'", "names"});
    require_feature_error(feature(R"("kind": "location", "id": "a", "accessible": "yes")", kSquare),
                          {"id 'a'", "accessible"});
  }
  SECTION("target properties") {
    const std::string point = R"({"type": "Point", "coordinates": [1, 1]})";
    require_feature_error(feature(R"("kind": "target", "target": "person", "sigma_m": 0)", point), {"sigma_m", "> 0"});
    require_feature_error(feature(R"("kind": "target", "target": "person", "sigma_m": -1)", point), {"sigma_m", "> 0"});
    require_feature_error(feature(R"("kind": "target", "target": "person", "weight": 0)", point), {"weight", "> 0"});
    require_feature_error(feature(R"("kind": "target", "target": "person", "weight": "2")", point),
                          {"weight", "number"});
    require_feature_error(feature(R"("kind": "target", "target": "any")", point), {"reserved"});
    require_feature_error(feature(R"("kind": "target")", point), {"properties.target", "missing"});
    require_feature_error(feature(R"("kind": "target", "target": "food", "sigma_m": 1)", kSquare),
                          {"Point targets only"});
  }
  SECTION("structure properties") {
    const std::string line = R"({"type": "LineString", "coordinates": [[0,0],[1,0]]})";
    require_feature_error(feature(R"("kind": "structure", "structure": "stairs", "id": "s1")", line),
                          {"id 's1'", "unknown structure 'stairs'"});
    require_feature_error(feature(R"("kind": "structure", "structure": "wall", "state": "open")", line),
                          {"only doors"});
    require_feature_error(feature(R"("kind": "structure", "structure": "door", "state": "ajar")", line),
                          {"'open' or 'closed'"});
    require_feature_error(feature(R"("kind": "structure", "structure": "wall", "height_m": -2)", line), {"height_m"});
    require_feature_error(feature(R"("kind": "structure", "structure": "door", "class": "desk")", line),
                          {"only furniture"});
    require_feature_error(feature(R"("kind": "structure", "structure": "wall")",
                                  R"({"type": "LineString", "coordinates": [[0,0],[0,0]]})"),
                          {"2 distinct positions"});
  }
  SECTION("malformed features") {
    require_feature_error(R"({"type": "Feature", "geometry": null})", {"properties"});
    require_feature_error(R"({"type": "Feature", "properties": {"kind": "location", "id": "g"}, "geometry": null})",
                          {"id 'g'", "geometry: missing"});
    require_feature_error(R"({"type": "Thing", "properties": {}})", {"must be \"Feature\""});
    require_feature_error("42", {"Feature object"});
  }
}

TEST_CASE("save then load gives the same map", "[semantic_map][round_trip]") {
  const std::string text = collection({
      feature(R"("kind": "location", "id": "cse101", "names": ["Mike's office"], "category": "office")",
              polygon("[[0.1,0.2],[4.123456789012345,0],[4,4.7],[0,4],[0.1,0.2]], [[1,1],[1,2],[2,2],[2,1],[1,1]]")),
      feature(R"("kind": "location", "id": "lab", "accessible": false, "category": "lab")",
              R"({"type": "MultiPolygon", "coordinates": [[[[10,0],[12,0],[12,2],[10,2],[10,0]]],
                                                           [[[20,0],[22,0],[22,2],[20,2],[20,0]]]]})"),
      feature(R"("kind": "target", "target": "person", "sigma_m": 0.3, "weight": 2.5)",
              R"({"type": "Point", "coordinates": [1.0000000000000002, -2.5]})"),
      feature(R"("kind": "target", "target": "food")", kSquare),
      feature(R"("kind": "structure", "structure": "door", "state": "closed", "id": "d1", "height_m": 2.1)",
              R"({"type": "LineString", "coordinates": [[4,1],[4,2]]})"),
      feature(R"("kind": "structure", "structure": "furniture", "class": "whiteboard")", kSquare),
      feature(R"("kind": "structure", "structure": "window")",
              R"({"type": "LineString", "coordinates": [[0,0],[3,0],[3,1]]})"),
  });
  const SemanticMap original = parse_semantic_map(text);
  qaview::test::TempDir dir;
  const auto path = dir / "floor.geojson";
  save_semantic_map(original, path);
  const SemanticMap loaded = load_semantic_map(path);
  CHECK(loaded == original);
  CHECK(loaded.locations.at(0).area.at(0).outer.at(1).x() == 4.123456789012345);  // exact doubles

  // The saved file is labelled as map-frame metres.
  std::ifstream in(path);
  std::string saved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(saved, Contains(R"("frame": "map")"));

  // Changing anything breaks the equality (the comparison can fail).
  SemanticMap changed = loaded;
  changed.structures.at(0).open = true;
  CHECK_FALSE(changed == original);
}

TEST_CASE("saving an invalid map is refused and leaves no file", "[semantic_map][round_trip]") {
  SemanticMap map;
  Location bowtie;
  bowtie.id = "bowtie";
  bowtie.area.push_back(Polygon{{{0, 0}, {4, 4}, {4, 0}, {0, 4}}, {}});
  map.locations.push_back(bowtie);
  qaview::test::TempDir dir;
  CHECK_THROWS_AS(save_semantic_map(map, dir / "bad.geojson"), qaview::InvalidArgument);
  CHECK_FALSE(std::filesystem::exists(dir / "bad.geojson"));
}

TEST_CASE("a missing GeoJSON file is an IoError naming it", "[semantic_map][errors]") {
  qaview::test::TempDir dir;
  try {
    (void)load_semantic_map(dir / "absent.geojson");
    FAIL("no error");
  } catch (const qaview::IoError& e) {
    CHECK_THAT(e.what(), Contains("absent.geojson"));
  }
}

TEST_CASE("load errors name the file path", "[semantic_map][errors]") {
  qaview::test::TempDir dir;
  const auto path = dir / "broken.geojson";
  std::ofstream(path) << collection(
      {feature(R"("kind": "location", "id": "bowtie")", polygon("[[0,0],[4,4],[4,0],[0,4],[0,0]]"))});
  try {
    (void)load_semantic_map(path);
    FAIL("no error");
  } catch (const qaview::FormatError& e) {
    CHECK(e.path() == path.string());
    CHECK(e.where() == "features[0] (id 'bowtie')");
  }
}

namespace {
std::filesystem::path write_region(const qaview::test::TempDir& dir, const std::string& text) {
  const auto path = dir / "room7-region.yaml";
  std::ofstream(path) << text;
  return path;
}

void require_region_error(const std::string& text, const std::string& fragment) {
  qaview::test::TempDir dir;
  const auto path = write_region(dir, text);
  try {
    (void)load_region_yaml(path);
    FAIL("no error for: " << text);
  } catch (const qaview::FormatError& e) {
    CHECK(e.path() == path.string());
    CHECK_THAT(e.what(), Contains("room7-region.yaml"));
    CHECK_THAT(e.what(), Contains(fragment));
  }
}
}  // namespace

TEST_CASE("the original single-region YAML loads as a normalised location", "[semantic_map][region]") {
  qaview::test::TempDir dir;
  // Clockwise, closing vertex repeated, as the original files are.
  const auto path =
      write_region(dir, "coordinates:\n- [0, 0]\n- [0, 3]\n- [2, 3]\n- [2, 0]\n- [0, 0]\ntype: dimension\n");
  const Location l = load_region_yaml(path);
  CHECK(l.id == "room7-region");
  CHECK(l.accessible);
  REQUIRE(l.area.size() == 1);
  CHECK(l.area[0].outer == Ring{{0, 0}, {2, 0}, {2, 3}, {0, 3}});
  CHECK(area(l.area) == 6.0);
  CHECK(load_region_yaml(path, "cse491").id == "cse491");
  // Without the closing vertex and without `type` it is the same polygon.
  const auto open = dir / "open.yaml";
  std::ofstream(open) << "coordinates: [[0, 0], [2, 0], [2, 3], [0, 3]]\n";
  CHECK(load_region_yaml(open).area == l.area);
}

TEST_CASE("region YAML errors name the file and the key or vertex", "[semantic_map][region][errors]") {
  require_region_error("type: dimension\n", "key 'coordinates'");
  require_region_error("coordinates: 5\n", "list of [x, y]");
  require_region_error("coordinates: [[0, 0], [1], [1, 1]]\n", "coordinates[1]");
  require_region_error("coordinates: [[0, 0], [1, zero], [1, 1]]\n", "coordinates[1]");
  require_region_error("coordinates: [[0, 0], [1, .nan], [1, 1]]\n", "not finite");
  require_region_error("coordinates: [[0, 0], [1, .inf], [1, 1]]\n", "not finite");
  require_region_error("coordinates: [[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]\n", "self-intersects");
  require_region_error("coordinates: [[0, 0], [1, 0], [0, 0]]\n", "3 distinct");
  require_region_error("coordinates: [[0, 0], [1, 0], [1, 1]]\nname: x\n", "unknown key");
  require_region_error("coordinates: [[0, 0], [1, 0]\n", "line");
  qaview::test::TempDir dir;
  CHECK_THROWS_AS(load_region_yaml(dir / "absent.yaml"), qaview::IoError);
}

TEST_CASE("check_inside accepts overlapping annotations and names one outside the map", "[semantic_map][bounds]") {
  MapGeometry grid;
  grid.width = 100;
  grid.height = 50;
  grid.resolution = 0.1;
  grid.origin = Vector2d(-5, -2);  // extent [-5, 5] x [-2, 3]
  const std::string inside = collection({
      feature(R"("kind": "location", "id": "half_in")", polygon("[[4,0],[8,0],[8,1],[4,1],[4,0]]")),
      feature(R"("kind": "location", "id": "around")", polygon("[[-9,-9],[9,-9],[9,9],[-9,9],[-9,-9]]")),
      feature(R"("kind": "target", "target": "person", "sigma_m": 1)", R"({"type": "Point", "coordinates": [8, 0]})"),
      feature(R"("kind": "structure", "structure": "wall")",
              R"({"type": "LineString", "coordinates": [[-6,0],[6,0]]})"),
  });
  CHECK_NOTHROW(check_inside(parse_semantic_map(inside), grid, "floor.geojson"));

  const auto require_outside = [&](const std::string& bad, const std::string& where) {
    try {
      check_inside(parse_semantic_map(collection({bad})), grid, "floor.geojson");
      FAIL("no error for " << bad);
    } catch (const qaview::FormatError& e) {
      CHECK(e.path() == "floor.geojson");
      CHECK(e.where() == where);
      CHECK_THAT(e.what(), Contains("outside the map"));
    }
  };
  require_outside(feature(R"("kind": "location", "id": "annex")", polygon("[[6,0],[8,0],[8,1],[6,1],[6,0]]")),
                  "locations[0] (id 'annex')");
  // A donut whose hole holds the whole map does not overlap it.
  require_outside(
      feature(
          R"("kind": "location", "id": "ring")",
          polygon("[[-50,-50],[50,-50],[50,50],[-50,50],[-50,-50]], [[-20,-20],[-20,20],[20,20],[20,-20],[-20,-20]]")),
      "locations[0] (id 'ring')");
  require_outside(
      feature(R"("kind": "target", "target": "mail", "sigma_m": 0.5)", R"({"type": "Point", "coordinates": [7.1, 0]})"),
      "targets[0] (target 'mail')");
  require_outside(feature(R"("kind": "structure", "structure": "door", "id": "d9")",
                          R"({"type": "LineString", "coordinates": [[6,4],[5.5,5]]})"),
                  "structures[0] (id 'd9')");
}

// The world manifest world.yaml, camera/robot parameter validation, and load_world.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/world/world.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace qaview::world;
using qaview::FormatError;
using qaview::IoError;

namespace {

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  REQUIRE(out.good());
}

const std::string kMinimal = "map: floor.yaml\nsemantics: floor.geojson\nknowledge: kb.sqlite\n";

}  // namespace

TEST_CASE("camera and robot parameters: the paper's defaults are valid, each bound names its field") {
  CHECK_FALSE(CameraParameters{}.validate());
  CHECK_FALSE(RobotParameters{}.validate());
  CHECK(CameraParameters{}.height_m == 1.31);
  CHECK(CameraParameters{}.hfov_deg == 97.0);
  CHECK(CameraParameters{}.vfov_deg == 79.0);
  CHECK(CameraParameters{}.rays_h == 100);
  CHECK(CameraParameters{}.rays_v == 100);
  CHECK(CameraParameters{}.max_range_m == 15.0);
  CHECK(CameraParameters{}.yaws == 12);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    void (*set)(CameraParameters&, double);
    double value;
    const char* reason;  // empty: valid
  };
  const std::vector<Case> cases = {
      {[](CameraParameters& c, double v) { c.hfov_deg = v; }, 0.0, "hfov_deg: must be in (0, 180)"},
      {[](CameraParameters& c, double v) { c.hfov_deg = v; }, 180.0, "hfov_deg: must be in (0, 180)"},
      {[](CameraParameters& c, double v) { c.hfov_deg = v; }, 179.9, ""},
      {[](CameraParameters& c, double v) { c.hfov_deg = v; }, nan, "hfov_deg: must be in (0, 180)"},
      {[](CameraParameters& c, double v) { c.vfov_deg = v; }, -1.0, "vfov_deg: must be in (0, 180)"},
      {[](CameraParameters& c, double v) { c.vfov_deg = v; }, 0.01, ""},
      {[](CameraParameters& c, double v) { c.rays_h = static_cast<int>(v); }, 0, "rays_h: must be in [1, 4096] rays"},
      {[](CameraParameters& c, double v) { c.rays_h = static_cast<int>(v); }, 1, ""},
      {[](CameraParameters& c, double v) { c.rays_h = static_cast<int>(v); }, 100000, "rays_h: must be in [1, 4096]"},
      {[](CameraParameters& c, double v) { c.rays_h = static_cast<int>(v), c.rays_v = 10; }, 4096, ""},
      // 4096 × 100 rays of 15 m: more work than the product bound allows (issue 27).
      {[](CameraParameters& c, double v) { c.rays_h = static_cast<int>(v); }, 4096,
       "max_range_m: rays_h × rays_v × max_range_m must be at most 2·10^6 ray-metres"},
      {[](CameraParameters& c, double v) { c.rays_v = static_cast<int>(v); }, -3, "rays_v: must be in [1, 4096] rays"},
      {[](CameraParameters& c, double v) { c.max_range_m = v; }, 0.0, "max_range_m: must be in (0, 1000] m"},
      {[](CameraParameters& c, double v) { c.max_range_m = v; }, inf, "max_range_m: must be in (0, 1000] m"},
      {[](CameraParameters& c, double v) { c.height_m = v; }, nan, "height_m: must be in [-100, 100] m"},
      {[](CameraParameters& c, double v) { c.height_m = v; }, -0.5, ""},  // below the floor is odd but finite
      {[](CameraParameters& c, double v) { c.yaws = static_cast<int>(v); }, 0, "yaws: must be in [1, 360]"},
      {[](CameraParameters& c, double v) { c.yaws = static_cast<int>(v); }, 1000000, "yaws: must be in [1, 360]"},
      {[](CameraParameters& c, double v) { c.yaws = static_cast<int>(v); }, 360, ""},
      {[](CameraParameters& c, double v) { c.yaws = static_cast<int>(v); }, 1, ""},
      {[](CameraParameters& c, double v) { c.pitch_deg = v; }, 90.5, "pitch_deg: must be in [-90, 90]"},
      {[](CameraParameters& c, double v) { c.pitch_deg = v; }, -90.0, ""},
  };
  for (const Case& c : cases) {
    CameraParameters camera;
    c.set(camera, c.value);
    INFO("value " << c.value);
    if (std::string(c.reason).empty()) {
      CHECK_FALSE(camera.validate());
    } else {
      REQUIRE(camera.validate());
      CHECK_THAT(camera.validate()->message(), Catch::StartsWith(c.reason));
    }
  }
  RobotParameters robot;
  robot.radius_m = 0.0;
  REQUIRE(robot.validate());
  CHECK_THAT(robot.validate()->message(), Catch::StartsWith("radius_m: must be in (0, 10] m"));
  robot.radius_m = nan;
  REQUIRE(robot.validate());
  CHECK(robot.validate()->field == "radius_m");
  robot.radius_m = 0.01;
  CHECK_FALSE(robot.validate());
}

TEST_CASE("world manifest: every key, paths relative to the manifest") {
  qaview::test::TempDir dir;
  const fs::path manifest = dir / "site/world.yaml";
  write_file(manifest,
             "# the example floor\n"
             "map: maps/floor.yaml\n"
             "semantics: ./floor.geojson\n"
             "knowledge: ../shared/kb.sqlite\n"
             "octomap: " +
                 (dir / "prior.bt").string() +
                 "\n"
                 "topomap: topo.yaml\n"
                 "camera: {height_m: 1.2, hfov_deg: 90, vfov_deg: 60.5, rays_h: 64, rays_v: 48,\n"
                 "         max_range_m: 10, pitch_deg: -5, yaws: 8}\n"
                 "robot:\n"
                 "  radius_m: 0.25\n");
  const WorldManifest m = load_world_manifest(manifest);
  const fs::path site = fs::absolute(dir.path() / "site");
  CHECK(m.map == site / "maps" / "floor.yaml");
  CHECK(m.semantics == site / "floor.geojson");
  CHECK(m.knowledge == fs::absolute(dir.path()) / "shared" / "kb.sqlite");
  REQUIRE(m.octomap);
  CHECK(*m.octomap == dir / "prior.bt");
  REQUIRE(m.topomap);
  CHECK(*m.topomap == site / "topo.yaml");
  CHECK(m.camera.height_m == 1.2);
  CHECK(m.camera.hfov_deg == 90.0);
  CHECK(m.camera.vfov_deg == 60.5);
  CHECK(m.camera.rays_h == 64);
  CHECK(m.camera.rays_v == 48);
  CHECK(m.camera.max_range_m == 10.0);
  CHECK(m.camera.pitch_deg == -5.0);
  CHECK(m.camera.yaws == 8);
  CHECK(m.robot.radius_m == 0.25);
}

TEST_CASE("world manifest: optional keys default to the paper's values") {
  qaview::test::TempDir dir;
  SECTION("absent") {
    write_file(dir / "world.yaml", kMinimal);
  }
  SECTION("empty values") {
    write_file(dir / "world.yaml", kMinimal + "octomap: ~\ntopomap:\ncamera:\nrobot: {}\n");
  }
  SECTION("some camera values") {
    write_file(dir / "world.yaml", kMinimal + "camera: {yaws: 12, rays_h: 100}\n");
  }
  const WorldManifest m = load_world_manifest(dir / "world.yaml");
  CHECK(m.map == fs::absolute(dir.path()) / "floor.yaml");
  CHECK_FALSE(m.octomap);
  CHECK_FALSE(m.topomap);
  const CameraParameters defaults;
  CHECK(m.camera.height_m == defaults.height_m);
  CHECK(m.camera.hfov_deg == defaults.hfov_deg);
  CHECK(m.camera.vfov_deg == defaults.vfov_deg);
  CHECK(m.camera.rays_h == defaults.rays_h);
  CHECK(m.camera.rays_v == defaults.rays_v);
  CHECK(m.camera.max_range_m == defaults.max_range_m);
  CHECK(m.camera.pitch_deg == defaults.pitch_deg);
  CHECK(m.camera.yaws == defaults.yaws);
  CHECK(m.robot.radius_m == RobotParameters{}.radius_m);
}

TEST_CASE("world manifest: errors name the file and the key") {
  struct Case {
    const char* name;
    std::string text;
    std::string where;
    std::string what;
  };
  const std::vector<Case> cases = {
      {"unknown key", kMinimal + "maps: x.yaml\n", "key 'maps'", "unknown key (expected one of map, semantics"},
      {"missing map", "semantics: a.geojson\nknowledge: kb.sqlite\n", "key 'map'", "missing"},
      {"missing semantics", "map: a.yaml\nknowledge: kb.sqlite\n", "key 'semantics'", "missing"},
      {"missing knowledge", "map: a.yaml\nsemantics: a.geojson\n", "key 'knowledge'", "missing"},
      {"duplicate key", kMinimal + "map: other.yaml\n", "key 'map'", "given twice"},
      {"path not a string", "map: [a, b]\nsemantics: a.geojson\nknowledge: kb.sqlite\n", "key 'map'", "must be a path"},
      {"empty path", "map: ''\nsemantics: a.geojson\nknowledge: kb.sqlite\n", "key 'map'", "must be a path"},
      {"required path null", "map:\nsemantics: a.geojson\nknowledge: kb.sqlite\n", "key 'map'", "must be a path"},
      {"unknown camera key", kMinimal + "camera: {fov: 90}\n", "key 'camera.fov'",
       "unknown key (expected one of height_m"},
      {"camera not a mapping", kMinimal + "camera: [1, 2]\n", "key 'camera'", "must be a mapping"},
      {"hfov 180", kMinimal + "camera: {hfov_deg: 180}\n", "key 'camera.hfov_deg'", "must be in (0, 180) (got 180)"},
      {"hfov 0", kMinimal + "camera: {hfov_deg: 0}\n", "key 'camera.hfov_deg'", "must be in (0, 180)"},
      {"vfov negative", kMinimal + "camera: {vfov_deg: -10}\n", "key 'camera.vfov_deg'", "must be in (0, 180)"},
      {"rays 0", kMinimal + "camera: {rays_h: 0}\n", "key 'camera.rays_h'", "must be in [1, 4096] rays"},
      {"rays fractional", kMinimal + "camera: {rays_v: 1.5}\n", "key 'camera.rays_v'",
       "must be an integer (got '1.5')"},
      {"range 0", kMinimal + "camera: {max_range_m: 0}\n", "key 'camera.max_range_m'", "must be in (0, 1000] m"},
      {"height nan", kMinimal + "camera: {height_m: .nan}\n", "key 'camera.height_m'", "must be finite"},
      {"yaws 0", kMinimal + "camera: {yaws: 0}\n", "key 'camera.yaws'", "must be in [1, 360]"},
      {"not a number", kMinimal + "camera: {hfov_deg: wide}\n", "key 'camera.hfov_deg'",
       "must be a number (got 'wide')"},
      {"camera value a list", kMinimal + "camera: {hfov_deg: [90]}\n", "key 'camera.hfov_deg'", "must be a number"},
      {"duplicate camera key", kMinimal + "camera: {yaws: 4, yaws: 8}\n", "key 'camera.yaws'", "given twice"},
      {"robot radius 0", kMinimal + "robot: {radius_m: 0}\n", "key 'robot.radius_m'", "must be in (0, 10] m"},
      {"unknown robot key", kMinimal + "robot: {radius: 0.3}\n", "key 'robot.radius'", "unknown key"},
      {"a list document", "- map\n- semantics\n", "document", "must be a mapping"},
      {"an empty file", "", "document", "must be a mapping"},
      {"invalid YAML", "map: [a.yaml\nsemantics: b\n", "line ", "invalid YAML"},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      qaview::test::TempDir dir;
      const auto path = dir / "world.yaml";
      write_file(path, c.text);
      try {
        load_world_manifest(path);
        FAIL("no FormatError");
      } catch (const FormatError& e) {
        CHECK(e.path() == path.string());
        CHECK_THAT(e.where(), Catch::StartsWith(c.where));
        CHECK_THAT(e.what(), Catch::StartsWith(path.string() + ": " + e.where() + ": ") && Catch::Contains(c.what));
      }
    }
  }
}

TEST_CASE("world manifest: a missing manifest is an IoError") {
  qaview::test::TempDir dir;
  CHECK_THROWS_AS(load_world_manifest(dir / "world.yaml"), IoError);
  CHECK_THROWS_AS(load_world(dir / "world.yaml"), IoError);
}

namespace {

/// A small world on disk: a 2 m × 1 m free map at 0.1 m, one location, a knowledge base.
struct TinyWorld {
  qaview::test::TempDir dir;
  fs::path manifest = dir / "world/world.yaml";
  TinyWorld() {
    fs::create_directories(dir / "world/maps");
    MapGeometry geometry;
    geometry.width = 20;
    geometry.height = 10;
    geometry.resolution = 0.1;
    geometry.origin = {-1.0, 0.0};
    save_occupancy_map(OccupancyMap(geometry, kFreeValue), dir / "world/maps/floor.yaml");
    write_file(dir / "world/floor.geojson",
               R"({"type": "FeatureCollection", "frame": "map", "features": [
                   {"type": "Feature", "properties": {"kind": "location", "id": "cse101", "names": ["room 101"]},
                    "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [0.5, 0], [0.5, 0.5], [0, 0.5], [0, 0]]]}}]})");
    KnowledgeBaseContents kb;
    kb.locations = {{"cse101", "office", {"room 101"}}};
    kb.people = {{"Anna Kim", {"Anna"}, std::string("cse101")}};
    write_knowledge_base(kb, dir / "world/kb.sqlite");
    write_file(manifest,
               "map: maps/floor.yaml\nsemantics: floor.geojson\nknowledge: kb.sqlite\nrobot: {radius_m: 0.2}\n");
  }
};

}  // namespace

TEST_CASE("load_world: loads the map, the annotations and the knowledge base the manifest names") {
  TinyWorld tiny;
  const World world = load_world(tiny.manifest);
  CHECK(world.manifest.robot.radius_m == 0.2);
  CHECK(world.map.width() == 20);
  CHECK(world.map.height() == 10);
  CHECK(world.map.state(3, 4) == CellState::Free);
  REQUIRE(world.semantics.locations.size() == 1);
  CHECK(world.semantics.locations[0].id == "cse101");
  REQUIRE(world.knowledge.find_person("Anna Kim"));
  CHECK(world.knowledge.find_person("Anna Kim")->office == std::optional<std::string>("cse101"));
}

TEST_CASE("load_world: a failing part is reported with its own file") {
  TinyWorld tiny;
  SECTION("missing knowledge base") {
    fs::remove(tiny.dir / "world/kb.sqlite");
    try {
      load_world(tiny.manifest);
      FAIL("no IoError");
    } catch (const IoError& e) {
      CHECK(e.path() == fs::absolute(tiny.dir / "world/kb.sqlite").lexically_normal().string());
    }
  }
  SECTION("a knowledge base that is not SQLite") {
    write_file(tiny.dir / "world/kb.sqlite", "not a database");
    CHECK_THROWS_AS(load_world(tiny.manifest), FormatError);
  }
  SECTION("annotations outside the map") {
    write_file(tiny.dir / "world/floor.geojson",
               R"({"type": "FeatureCollection", "frame": "map", "features": [
                   {"type": "Feature", "properties": {"kind": "location", "id": "far"},
                    "geometry": {"type": "Polygon", "coordinates": [[[50, 50], [51, 50], [51, 51], [50, 51], [50, 50]]]}}]})");
    try {
      load_world(tiny.manifest);
      FAIL("no FormatError");
    } catch (const FormatError& e) {
      CHECK_THAT(e.path(), Catch::EndsWith("floor.geojson"));
    }
  }
}

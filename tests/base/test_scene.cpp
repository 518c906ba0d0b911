// load_scene: which M3D, map and viewpoints a scene gets from the files given.
#include <catch2/catch.hpp>

#include <fstream>

#include "example_world.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/core/error.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/world/prior.hpp"
#include "scanned_building.hpp"

using namespace qaview;
namespace fs = std::filesystem;

TEST_CASE("a world alone: the prior, the world's map and camera, viewpoints built with camera.yaws") {
  base::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  const auto scene = base::load_scene(in);
  REQUIRE(scene.world);
  CHECK(scene.voxel_source == base::VoxelSource::Prior);
  CHECK(scene.topomap_source == base::TopomapSource::Built);
  CHECK(scene.voxels.occupied_count() == world::build_prior(*scene.world).occupied_count());
  CHECK(scene.map.geometry().width == scene.world->map.width());
  CHECK(scene.camera.hfov_deg == 97.0);
  REQUIRE_FALSE(scene.topomap.places.empty());
  for (const auto& p : scene.topomap.places) CHECK(p.views.size() == 12u);
  CHECK_FALSE(scene.region);
}

TEST_CASE("an octomap and a region: the octree's projection as the map, the given topomap") {
  const test::TempDir dir;
  base::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  const auto full = base::load_scene(in);
  topology::TopologicalMap small = full.topomap;
  small.places.resize(5);
  small.edges.clear();
  topology::save_topological_map_json(small, dir / "t.json");
  {
    std::ofstream r(dir / "kitchen.yaml");
    r << "coordinates: [[10.0, 12.0], [15.0, 12.0], [15.0, 17.4], [10.0, 17.4]]\n";
  }
  base::SceneSources only;
  only.octomap = test::example_world_dir() / "truth.bt";
  only.region = dir / "kitchen.yaml";
  only.topomap = dir / "t.json";
  const auto scene = base::load_scene(only);
  CHECK_FALSE(scene.world);
  CHECK(scene.voxel_source == base::VoxelSource::Octomap);
  CHECK(scene.topomap_source == base::TopomapSource::Topomap);
  CHECK(scene.topomap.places.size() == 5u);
  REQUIRE(scene.region);
  CHECK(scene.region->id == "kitchen");
  CHECK(scene.map.width() > 0);
  CHECK(scene.map.resolution() == Approx(0.05));
}

namespace {

/// Whether every place of `scene` stands on a free cell of its map, and how many lie inside the
/// building / south of it (outside, seen through the window).
struct PlaceCount {
  std::size_t on_free = 0, inside = 0, outside = 0, views = 0;
};
PlaceCount count_places(const base::Scene& scene) {
  PlaceCount c;
  const auto& g = scene.map.geometry();
  for (const auto& p : scene.topomap.places) {
    const auto cell = g.world_to_cell(p.position);
    c.on_free += g.contains(cell.x(), cell.y()) && scene.map.state(cell.x(), cell.y()) == world::CellState::Free;
    c.inside += test::inside_building(p.position.x(), p.position.y());
    c.outside += p.position.y() < 0.0;
    c.views += p.views.size();
  }
  return c;
}

}  // namespace

TEST_CASE("an octomap built from scans, no map: viewpoints only in the known free space reachable from the start") {
  const test::TempDir dir;
  test::scanned_building().save(dir / "scans.bt");
  {
    std::ofstream r(dir / "room-b.yaml");
    r << "coordinates: [[5.1, 0.2], [9.8, 0.2], [9.8, 5.8], [5.1, 5.8]]\n";
  }
  base::SceneSources in;
  in.octomap = dir / "scans.bt";
  in.region = dir / "room-b.yaml";
  base::SceneOptions options;
  options.topomap.gibbs.start_point = Eigen::Vector2d(2.0, 2.0);  // room A
  const auto scene = base::load_scene(in, options);
  REQUIRE(scene.derived_map);
  CHECK(scene.derived_map->free_space == world::FreeSpace::Derive);
  CHECK(scene.derived_map->unknown_cells > 0);
  REQUIRE_FALSE(scene.topomap.places.empty());
  const PlaceCount c = count_places(scene);
  CHECK(c.on_free == scene.topomap.places.size());
  CHECK(c.inside == scene.topomap.places.size());  // both rooms (the door joins them), never outside
  CHECK(c.views == scene.topomap.places.size() * 12u);

  // Started on the ground outside the window: the places keep to that patch of known free space.
  options.topomap.gibbs.start_point = Eigen::Vector2d(2.25, -1.5);
  const auto outside = base::load_scene(in, options);
  const PlaceCount o = count_places(outside);
  REQUIRE_FALSE(outside.topomap.places.empty());
  CHECK(o.on_free == outside.topomap.places.size());
  CHECK(o.outside == outside.topomap.places.size());

  // The occupied-only rule on the same tree spreads places over the unknown bounding box too.
  options.topomap.gibbs.start_point = Eigen::Vector2d(2.0, 2.0);
  options.projection.free_space = world::FreeSpace::AssumeFree;
  const auto assumed = base::load_scene(in, options);
  CHECK(assumed.derived_map->unknown_cells == 0);
  CHECK(count_places(assumed).outside > 0);
  WARN("scanned building: " << c.views << " viewpoints (" << scene.topomap.places.size() << " places), all inside; "
                            << "assuming free: " << count_places(assumed).outside << " of "
                            << assumed.topomap.places.size() << " places outside");
}

TEST_CASE("an octomap whose height band tells nothing is the octomap file's fault") {
  const test::TempDir dir;
  world::VoxelMap floor(0.1);
  for (double x = 0.05; x < 2.0; x += 0.1)
    for (double y = 0.05; y < 2.0; y += 0.1) floor.octree().updateNode(octomap::point3d(x, y, -0.05), true);
  floor.save(dir / "floor.bt");
  {
    std::ofstream r(dir / "r.yaml");
    r << "coordinates: [[0, 0], [1, 0], [1, 1], [0, 1]]\n";
  }
  base::SceneSources in;
  in.octomap = dir / "floor.bt";
  in.region = dir / "r.yaml";
  try {
    base::load_scene(in);
    FAIL("no error");
  } catch (const FormatError& e) {
    CHECK_THAT(e.what(), Catch::Contains("floor.bt") && Catch::Contains("octree") &&
                             Catch::Contains("neither free nor occupied"));
  }
  base::SceneOptions bad;
  bad.projection.min_z_m = 3.0;
  CHECK_THROWS_WITH(base::load_scene(in, bad), Catch::Contains("SceneOptions::projection"));
}

TEST_CASE("load_scene refuses what it cannot score on, naming what is missing") {
  CHECK_THROWS_AS(base::load_scene({}), InvalidArgument);
  base::SceneSources only_octomap;
  only_octomap.octomap = test::example_world_dir() / "truth.bt";
  CHECK_THROWS_WITH(base::load_scene(only_octomap), Catch::Contains("region"));
  base::SceneSources missing;
  missing.world = test::example_world_dir() / "no-such-world.yaml";
  CHECK_THROWS_AS(base::load_scene(missing), IoError);
  CHECK(base::to_string(base::VoxelSource::WorldOctomap) == "world octomap");
  CHECK(base::to_string(base::TopomapSource::Built) == "built");
}

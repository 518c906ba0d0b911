// load_scene: which M3D, map and viewpoints a scene gets from the files given.
#include <catch2/catch.hpp>

#include <fstream>

#include "example_world.hpp"
#include "qaview/core/error.hpp"
#include "qaview/pipeline/scene.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/world/prior.hpp"

using namespace qaview;
namespace fs = std::filesystem;

TEST_CASE("a world alone: the prior, the world's map and camera, viewpoints built with camera.yaws") {
  pipeline::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  const auto scene = pipeline::load_scene(in);
  REQUIRE(scene.world);
  CHECK(scene.voxel_source == pipeline::VoxelSource::Prior);
  CHECK(scene.topomap_source == pipeline::TopomapSource::Built);
  CHECK(scene.voxels.occupied_count() == world::build_prior(*scene.world).occupied_count());
  CHECK(scene.map.geometry().width == scene.world->map.width());
  CHECK(scene.camera.hfov_deg == 97.0);
  REQUIRE_FALSE(scene.topomap.places.empty());
  for (const auto& p : scene.topomap.places) CHECK(p.views.size() == 12u);
  CHECK_FALSE(scene.region);
}

TEST_CASE("an octomap and a region: the octree's projection as the map, the given topomap") {
  const test::TempDir dir;
  pipeline::SceneSources in;
  in.world = test::example_world_dir() / "world.yaml";
  const auto full = pipeline::load_scene(in);
  topology::TopologicalMap small = full.topomap;
  small.places.resize(5);
  small.edges.clear();
  topology::save_topological_map_json(small, dir / "t.json");
  {
    std::ofstream r(dir / "kitchen.yaml");
    r << "coordinates: [[10.0, 12.0], [15.0, 12.0], [15.0, 17.4], [10.0, 17.4]]\n";
  }
  pipeline::SceneSources only;
  only.octomap = test::example_world_dir() / "truth.bt";
  only.region = dir / "kitchen.yaml";
  only.topomap = dir / "t.json";
  const auto scene = pipeline::load_scene(only);
  CHECK_FALSE(scene.world);
  CHECK(scene.voxel_source == pipeline::VoxelSource::Octomap);
  CHECK(scene.topomap_source == pipeline::TopomapSource::Topomap);
  CHECK(scene.topomap.places.size() == 5u);
  REQUIRE(scene.region);
  CHECK(scene.region->id == "kitchen");
  CHECK(scene.map.width() > 0);
  CHECK(scene.map.resolution() == Approx(0.05));
}

TEST_CASE("load_scene refuses what it cannot score on, naming what is missing") {
  CHECK_THROWS_AS(pipeline::load_scene({}), InvalidArgument);
  pipeline::SceneSources only_octomap;
  only_octomap.octomap = test::example_world_dir() / "truth.bt";
  CHECK_THROWS_WITH(pipeline::load_scene(only_octomap), Catch::Contains("region"));
  pipeline::SceneSources missing;
  missing.world = test::example_world_dir() / "no-such-world.yaml";
  CHECK_THROWS_AS(pipeline::load_scene(missing), IoError);
  CHECK(pipeline::to_string(pipeline::VoxelSource::WorldOctomap) == "world octomap");
  CHECK(pipeline::to_string(pipeline::TopomapSource::Built) == "built");
}

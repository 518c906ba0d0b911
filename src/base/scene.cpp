#include "qaview/base/scene.hpp"

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/world/octree_projection.hpp"

namespace qaview::base {

std::string to_string(VoxelSource source) {
  switch (source) {
    case VoxelSource::Octomap:
      return "octomap";
    case VoxelSource::WorldOctomap:
      return "world octomap";
    case VoxelSource::Prior:
      return "prior";
  }
  return "unknown";
}

std::string to_string(TopomapSource source) {
  switch (source) {
    case TopomapSource::Topomap:
      return "topomap";
    case TopomapSource::WorldTopomap:
      return "world topomap";
    case TopomapSource::Built:
      return "built";
  }
  return "unknown";
}

std::vector<std::filesystem::path> scene_files(const SceneSources& sources) {
  std::vector<std::filesystem::path> files;
  if (!sources.world.empty()) files = world::world_files(sources.world);
  if (!sources.map.empty())
    for (auto& f : world::occupancy_map_files(sources.map)) files.push_back(std::move(f));
  for (const auto* p : {&sources.octomap, &sources.region, &sources.topomap})
    if (!p->empty()) files.push_back(*p);
  return files;
}

namespace {

/// M2D from the scene's octree; a tree that tells nothing in the band is the octomap file's fault.
world::OccupancyMap derive_map(Scene& scene, const std::filesystem::path& octomap,
                               const world::ProjectionOptions& options) {
  throw_if_invalid(options.validate(), "SceneOptions::projection");
  world::OctreeProjection p;
  try {
    p = world::project_octree(scene.voxels.octree(), options);
  } catch (const InvalidArgument& e) {
    throw FormatError(octomap.string(), "octree", std::string(e.what()).substr(e.parameter().size() + 2));
  }
  scene.derived_map = DerivedMap{p.free_space, p.free_cells, p.occupied_cells, p.unknown_cells};
  return std::move(p.map);
}

}  // namespace

const world::Location* Scene::find_location(const std::string& id) const {
  if (region && region->id == id) return &*region;
  return world ? world->semantics.find_location(id) : nullptr;
}

Scene load_scene(const SceneSources& sources, const SceneOptions& options, const Progress& progress) {
  const Stopwatch clock;
  if (sources.world.empty() && sources.octomap.empty())
    throw InvalidArgument("SceneSources", "give a world, or an octomap and a region");
  if (sources.world.empty() && sources.region.empty())
    throw InvalidArgument("SceneSources::region", "an octomap without a world needs a region (the location)");
  Scene scene;
  if (!sources.world.empty()) {
    scene.world = world::load_world(sources.world);
    scene.camera = scene.world->manifest.camera;
    scene.robot = scene.world->manifest.robot;
  }
  // M3D.
  if (!sources.octomap.empty()) {
    scene.voxels = world::VoxelMap::load(sources.octomap, options.max_occupied_voxels);
    scene.voxel_source = VoxelSource::Octomap;
  } else if (scene.world->manifest.octomap) {
    scene.voxels = world::VoxelMap::load(*scene.world->manifest.octomap, options.max_occupied_voxels);
    scene.voxel_source = VoxelSource::WorldOctomap;
  } else {
    scene.voxels = world::build_prior(*scene.world, options.prior, progress);
    scene.voxel_source = VoxelSource::Prior;
  }
  progress.throw_if_cancelled();
  // M2D: the columns of the field and the pictures.
  if (!sources.map.empty())
    scene.map = world::load_occupancy_map(sources.map);
  else if (scene.world)
    scene.map = scene.world->map;
  else
    scene.map = derive_map(scene, sources.octomap, options.projection);
  if (scene.map.width() == 0) throw FormatError(sources.octomap.string(), "octree", "the OctoMap is empty");
  if (!sources.region.empty()) scene.region = world::load_region(sources.region, sources.region_location);
  // The candidate viewpoints.
  if (!sources.topomap.empty()) {
    scene.topomap = topology::read_topological_map(sources.topomap);
    scene.topomap_source = TopomapSource::Topomap;
  } else if (scene.world && scene.world->manifest.topomap) {
    scene.topomap = topology::read_topological_map(*scene.world->manifest.topomap);
    scene.topomap_source = TopomapSource::WorldTopomap;
  } else {
    topology::TopomapOptions t = options.topomap;
    t.views_per_place = scene.camera.yaws;
    t.gibbs.potentials.robot_radius_m = scene.robot.radius_m;
    scene.topomap = topology::build_topological_map(scene.map, t, progress).map;
    scene.topomap_source = TopomapSource::Built;
  }
  scene.load_seconds = clock.seconds();
  return scene;
}

}  // namespace qaview::base

#pragma once
/// @file
/// A scene: everything a question is scored on — M3D, the 2D map of its columns, the location
/// annotations and knowledge base (from a world) or one region, the candidate viewpoints, the
/// camera — loaded from the files a user has, with the defaults the paper uses for what is missing.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "qaview/core/progress.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/topology/topomap_builder.hpp"
#include "qaview/world/camera.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/octree_projection.hpp"
#include "qaview/world/prior.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"
#include "qaview/world/world.hpp"

namespace qaview::base {

/// Where a scene's inputs come from. Give `world`, or `octomap` and `region`; empty paths are
/// not given. Documented in docs/formats/world-manifest.md.
struct SceneSources {
  std::filesystem::path world;    ///< world.yaml: M2D, MS, D, camera and robot; its octomap / topomap if set
  std::filesystem::path octomap;  ///< M3D (.bt / .ot); replaces the world's octomap or prior
  std::filesystem::path region;   ///< one location (region YAML or GeoJSON, world::load_region)
  std::string region_location;    ///< which location of a GeoJSON region (empty: its only one)
  std::filesystem::path topomap;  ///< viewpoints (YAML or JSON); replaces the world's; else they are built
  std::filesystem::path map;      ///< M2D for the field's columns and the pictures; default the world's, else
                                  ///< derived from the octree (world::project_octree, SceneOptions::projection)
};

/// How missing parts are made.
struct SceneOptions {
  world::PriorOptions prior;         ///< M3D when neither `octomap` nor the world's octomap is given
  topology::TopomapOptions topomap;  ///< viewpoints when no topomap is given (views_per_place = camera.yaws);
                                     ///< its gibbs.start_point keeps them to the free space reachable from there
  /// An OctoMap with more occupied voxels (pruned leaves expanded) is refused before it is built.
  std::uint64_t max_occupied_voxels = world::VoxelMap::kMaxOccupiedVoxels;
  /// M2D derived from the octree when neither `map` nor a world is given: a tree holding free
  /// space (sensor-built) gives free, occupied and unknown columns, an occupied-only model free
  /// and occupied ones (FreeSpace::Auto).
  world::ProjectionOptions projection;
};

/// How M2D was derived from the octree.
struct DerivedMap {
  world::FreeSpace free_space = world::FreeSpace::AssumeFree;  ///< the rule used (Derive or AssumeFree)
  std::size_t free_cells = 0, occupied_cells = 0, unknown_cells = 0;
};

/// Where M3D came from.
enum class VoxelSource { Octomap, WorldOctomap, Prior };
/// Where the viewpoints came from.
enum class TopomapSource { Topomap, WorldTopomap, Built };

/// `octomap`, `world octomap`, `prior`.
std::string to_string(VoxelSource source);
/// `topomap`, `world topomap`, `built`.
std::string to_string(TopomapSource source);

/// The loaded inputs.
struct Scene {
  std::optional<world::World> world;      ///< W = (M2D, MS, D) with its manifest, when a world was given
  world::VoxelMap voxels;                 ///< M3D
  world::OccupancyMap map;                ///< M2D for columns and pictures
  std::optional<world::Location> region;  ///< the location given as a region file, if any
  topology::TopologicalMap topomap;       ///< the candidate viewpoints
  world::CameraParameters camera;         ///< the world's camera, or the paper's
  world::RobotParameters robot;           ///< the world's robot, or the paper's
  VoxelSource voxel_source = VoxelSource::Prior;
  TopomapSource topomap_source = TopomapSource::Built;
  std::optional<DerivedMap> derived_map;  ///< set when M2D was derived from the octree
  double load_seconds = 0;                ///< wall time of load_scene()

  /// The location `id`: the region when it is the one given, else the world's location of that
  /// id; nullptr when neither has it.
  const world::Location* find_location(const std::string& id) const;
};

/// Every file load_scene() reads for `sources` (world::world_files() and the given octomap,
/// region, topomap and map with its image), for a tool's output policy. Reads only the manifest
/// and map YAMLs.
std::vector<std::filesystem::path> scene_files(const SceneSources& sources);

/// Loads a scene: the world (load_world) if given; M3D from `octomap`, else the world's octomap,
/// else build_prior(world, options.prior); M2D from `map`, else the world's, else
/// project_octree(M3D, options.projection) (a tree whose height band holds neither free nor
/// occupied voxels is a FormatError naming the octomap file and `octree`);
/// the region (world::load_region) if given; the viewpoints from `topomap`, else the world's,
/// else build_topological_map(M2D, options.topomap) with camera.yaws views per place and the
/// robot's radius. Progress stages: those of build_topological_map. Throws InvalidArgument when
/// neither a world nor an octomap + region is given, and the loaders' typed errors (naming the
/// file and field), Cancelled.
Scene load_scene(const SceneSources& sources, const SceneOptions& options = {}, const Progress& progress = {});

}  // namespace qaview::base

#pragma once
/// @file
/// A 2D map derived from an octree, for worlds given as an OctoMap only (the candidate
/// viewpoints, the columns of the information field, the pictures).

#include <cstdint>
#include <string>

#include <octomap/OcTree.h>

#include "qaview/core/validation.hpp"
#include "qaview/world/occupancy_map.hpp"

namespace qaview::world {

/// What a column without an obstacle in the height band becomes.
enum class FreeSpace : std::uint8_t {
  /// Derive when the tree holds any free voxel, else AssumeFree.
  Auto,
  /// Respect what the tree knows: free where it has free space in the band (and no obstacle),
  /// unknown where it has neither free space nor an obstacle there (trees built from sensor data,
  /// e.g. octomap_server's, which hold free and occupied voxels).
  Derive,
  /// Free (models that hold occupied voxels only, such as the original system's: free and
  /// unknown cannot be told apart there).
  AssumeFree,
};

/// `auto`, `derive` or `assume-free`.
std::string to_string(FreeSpace mode);

/// Options of project_octree().
struct ProjectionOptions {
  double min_z_m = 0.1;  ///< bottom of the robot's height band, metres (the default skips the floor)
  double max_z_m = 2.0;  ///< top of the band, metres, >= min_z_m
  FreeSpace free_space = FreeSpace::Auto;

  /// std::nullopt when valid, else the field at fault and why (finite bounds, min_z_m <= max_z_m).
  Validation validate() const;
};

/// The map project_octree() made, and how.
struct OctreeProjection {
  OccupancyMap map;
  FreeSpace free_space = FreeSpace::AssumeFree;  ///< the rule used (Auto resolved)
  std::size_t free_cells = 0, occupied_cells = 0, unknown_cells = 0;
};

/// One cell per voxel column over the octree's xy bounds (its metric bounds, yaw 0); a column is
/// occupied when it holds an occupied voxel reaching into [min_z_m, max_z_m], else free or
/// unknown by options.free_space: with Derive free when a free voxel reaches into the band,
/// unknown otherwise; with AssumeFree free. Throws InvalidArgument for invalid options, and
/// naming `tree` when the band holds neither a free nor an occupied voxel (nothing there tells
/// free space from obstacles). An empty octree gives an empty map.
OctreeProjection project_octree(const octomap::OcTree& tree, const ProjectionOptions& options);

/// project_octree() with FreeSpace::Auto and the default band, returning only the map.
OccupancyMap project_octree(const octomap::OcTree& tree);

/// project_octree() with FreeSpace::Auto and the band [min_z_m, max_z_m], returning only the map.
OccupancyMap project_octree(const octomap::OcTree& tree, double min_z_m, double max_z_m);

}  // namespace qaview::world

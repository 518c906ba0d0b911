#pragma once
/// @file
/// A 2D map derived from an octree, for worlds given as an OctoMap only (the columns of the
/// information field, the pictures).

#include <octomap/OcTree.h>

#include "qaview/world/occupancy_map.hpp"

namespace qaview::world {

/// One cell per voxel column over the octree's xy bounds; a column is occupied when it holds an
/// occupied voxel reaching into [min_z_m, max_z_m] (metres; the default skips the floor), free
/// otherwise (models such as the original system's hold occupied voxels only, so free and unknown
/// cannot be told apart). Throws InvalidArgument when min_z_m > max_z_m; an empty octree gives an
/// empty map.
OccupancyMap project_octree(const octomap::OcTree& tree, double min_z_m = 0.1, double max_z_m = 2.0);

}  // namespace qaview::world

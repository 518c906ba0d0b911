#pragma once
// Finest-resolution occupied voxels of an octree (private).

#include <vector>

#include <octomap/OcTree.h>

#include "visibility/detail/key_table.hpp"

namespace qaview::visibility::detail {

/// Packed keys of every occupied voxel at the finest resolution (pruned coarse leaves are
/// expanded), sorted ascending. With a key box (inclusive), only voxels inside it.
std::vector<PackedKey> occupied_voxels(const octomap::OcTree& tree);
std::vector<PackedKey> occupied_voxels(const octomap::OcTree& tree, const octomap::OcTreeKey& min_key,
                                       const octomap::OcTreeKey& max_key);

}  // namespace qaview::visibility::detail

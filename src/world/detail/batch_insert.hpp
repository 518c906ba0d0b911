#pragma once
// Private: a depth frame into an octree as one batched update, with exactly the result of
// octomap::OccupancyOcTreeBase::insertPointCloud (discretize off, no bounding box):
//   1. every ray is traced with computeRayKeys' own DDA (the same arithmetic, so the same keys),
//      into two dense byte grids over the frame's key box (free and occupied; occupied end points
//      win, as in computeUpdate), in parallel;
//   2. the marked voxels are sorted in the octree's depth-first (Morton) order;
//   3. the tree is updated in one depth-first pass that descends from the deepest node shared
//      with the previous voxel, with insertPointCloud's per-voxel rule (log-odds hit / miss,
//      clamping, expanding pruned nodes, and its early exit for a voxel already saturated in the
//      update's direction), updating inner occupancy and pruning on the way back up.
// Each voxel is visited once instead of a root-to-leaf search per voxel, and no hash set is built.

#include <cstddef>
#include <span>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Core>

#include "qaview/world/voxel_map.hpp"

namespace qaview::world::detail {

/// Inserts `points` (map frame) seen from `origin`; points farther than `max_range` (< 0: no
/// limit) clear space up to the range only. Rays to `ground` points clear space up to and
/// including the point (octomap_server's ground points), unless another ray ends there. Returns
/// the classified changes. With `merge`, only the first ray (in input order) of each end voxel
/// is traced, and every ray's end voxel is marked (RayTracing::PerEndVoxel); a frame whose key
/// box is too large for the mark grids (no range limit) is traced exactly. Preconditions
/// (checked by the caller): finite points, origin inside the octree.
VoxelUpdate batch_insert(octomap::OcTree& tree, std::span<const Eigen::Vector3f> points,
                         std::span<const Eigen::Vector3f> ground, const Eigen::Vector3d& origin, double max_range,
                         bool merge);

}  // namespace qaview::world::detail

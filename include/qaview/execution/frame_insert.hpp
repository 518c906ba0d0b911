#pragma once
/// @file
/// A depth frame into M3D as the robot takes it: returns from the floor (which M3D, like the
/// prior, does not hold) clear the space up to them and mark nothing, invalid points are dropped
/// and counted, a frame from outside the octree is skipped. Used by the closed loop's LiveScorer
/// and by memory::patrol, so both update M3D alike.

#include <cstddef>

#include "qaview/execution/robot.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::execution {

/// How a frame is inserted. Defaults: the robot's floor at z = 0, the loop's tracing.
struct FrameInsertOptions {
  double floor_z_m = 0.0;  ///< z of the floor, metres
  /// Returns less than this above the floor (metres) are the floor: they clear the space up to
  /// them and mark nothing occupied (octomap_server's ground points).
  double ground_clearance_m = 0.05;
  world::RayTracing ray_tracing = world::RayTracing::PerEndVoxel;  ///< world::RayTracing
};

/// What inserting one frame did.
struct FrameInsert {
  world::VoxelUpdate update;       ///< what changed in M3D
  std::size_t points = 0;          ///< obstacle returns inserted
  std::size_t ground_points = 0;   ///< floor returns inserted as free space
  std::size_t dropped_points = 0;  ///< non-finite points and points outside the octree, skipped
  bool skipped = false;            ///< the frame's origin is not finite or outside the octree: nothing inserted
};

/// Inserts `frame` into `m3d` (its max_range_m as the range when finite and > 0, else none).
/// Never throws for bad data in the frame: it is counted or the frame skipped.
FrameInsert insert_frame(world::VoxelMap& m3d, const DepthFrame& frame, const FrameInsertOptions& options = {});

}  // namespace qaview::execution

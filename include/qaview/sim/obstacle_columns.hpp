#pragma once
/// @file
/// What a robot of a given height collides with in a true world: the columns of the voxel grid
/// (x, y keys) that hold an occupied voxel reaching into the robot's height band.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "qaview/world/voxel_map.hpp"

namespace qaview::sim {

/// A raster of the voxel grid's columns over the occupied voxels' extent: 1 where an occupied
/// voxel's box reaches into (z_lo, z_hi), 0 elsewhere and outside the raster.
struct ObstacleColumns {
  int kx0 = 0, ky0 = 0;           ///< the keys of the raster's first column
  int nx = 0, ny = 0;             ///< its size in columns (0 x 0: no obstacle at all)
  std::vector<std::uint8_t> hit;  ///< nx * ny flags, row after row of constant y key
  double z_lo = 0, z_hi = 0;      ///< the band (metres) it was made for

  /// Whether column (kx, ky) (voxel keys) is an obstacle.
  bool at(int kx, int ky) const noexcept {
    const int x = kx - kx0, y = ky - ky0;
    return x >= 0 && y >= 0 && x < nx && y < ny &&
           hit[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)] != 0;
  }
};

/// The obstacle columns of `voxels` for the band (z_lo, z_hi): one walk over its occupied voxels.
ObstacleColumns obstacle_columns(const world::VoxelMap& voxels, double z_lo, double z_hi);

}  // namespace qaview::sim

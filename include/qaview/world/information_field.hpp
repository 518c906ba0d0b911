#pragma once
/// @file
/// The information field P(I=1 | x, z) over the voxels of M3D for a descriptor z = (l, t).

#include <cstdint>
#include <string>
#include <vector>

#include <octomap/OcTreeKey.h>

#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::world {

/// An information descriptor z = (l, t): a location symbol and a target symbol.
struct Descriptor {
  std::string location;        ///< location symbol l (a Location id of the semantic map)
  std::string target = "any";  ///< target symbol t; `any` = uniform
  friend bool operator==(const Descriptor&, const Descriptor&) = default;
};

/// One voxel with a positive weight P(I=1 | x, z).
struct WeightedVoxel {
  octomap::OcTreeKey key;
  double weight = 0.0;
};

/// Sparse P(I=1 | x, z): only voxels with weight > 0, sorted by key_less() (x, then y, then z
/// key), each key once. Keys are finest-resolution keys of the VoxelMap it was computed on.
struct InformationField {
  std::vector<WeightedVoxel> voxels;
  double total_weight = 0.0;  ///< sum of weights
};

/// Computes P(I|x,z) = P(I|x,l) · P(I|x,t): P(I|x,l) = 1 for every occupied voxel whose column
/// (the M2D cell under the voxel centre, grid.world_to_cell) is in l's location_mask(); P(I|x,t) =
/// t's 2D distribution (target_distribution(), uniform for `any`) at that cell spread uniformly over
/// the occupied voxels of the column (all voxels above the cell, when cells are coarser than
/// voxels). So the weights of a column sum to the cell's probability, and total_weight is the mass
/// of t in l's cells that have occupied voxels. One pass over the occupied voxels above l's
/// bounding box. Throws InvalidArgument for an unknown location or a target without a prior. An
/// empty result (no occupied voxel in l) is not an error.
InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid,
                                           const SemanticMap& semantics, const Descriptor& z);

/// What a field needs besides M3D, computed once per descriptor: the location's cells, the
/// target's prior per cell and the box above the location. A field recomputed after every change
/// of M3D (execution::LiveScorer) then costs one pass over the occupied voxels in the box.
struct FieldInputs {
  std::vector<std::uint8_t> mask;    ///< location_mask() of the location
  std::vector<double> target_cells;  ///< the target's distribution per cell (row-major, cy = 0 first)
  Box3 box;                          ///< the voxels that can lie over the location's cells
};

/// The inputs for `location` and a per-cell target distribution. Throws InvalidArgument when
/// target_cells.size() != grid.size().
FieldInputs field_inputs(const MapGeometry& grid, const Location& location, std::vector<double> target_cells);

/// compute_information_field() from prepared inputs (of the same grid).
InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid, const FieldInputs& inputs);

/// Brings `field` (compute_information_field() of `inputs` on `voxels`) up to date after the
/// occupancy of the voxels `flipped` changed: only the columns of their cells are recomputed,
/// and the result equals compute_information_field(voxels, grid, inputs). Returns false when no
/// flipped voxel lies over a cell of the field (the field is unchanged).
bool update_information_field(InformationField& field, const VoxelMap& voxels, const MapGeometry& grid,
                              const FieldInputs& inputs, const std::vector<octomap::OcTreeKey>& flipped);

/// The same for an ad-hoc location (e.g. a region YAML) and an explicit per-cell target distribution
/// (row-major, cy = 0 first, as target_distribution(); not required to sum to 1). Throws
/// InvalidArgument when target_cells.size() != grid.size().
InformationField compute_information_field(const VoxelMap& voxels, const MapGeometry& grid, const Location& location,
                                           const std::vector<double>& target_cells);

}  // namespace qaview::world

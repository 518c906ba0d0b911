#pragma once
/// @file
/// Rasterisation of annotations onto the cells of M2D.

#include <cstdint>
#include <string_view>
#include <vector>

#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::world {

/// One byte per cell (row-major, cy = 0 first, as OccupancyMap): 1 when the cell centre lies in
/// the location's area, else 0.
std::vector<std::uint8_t> location_mask(const MapGeometry& grid, const Location& location);

/// Per-cell probability of target `target` (row-major, cy = 0 first), summing to 1 over the map:
/// the weighted mixture of its priors (Gaussians evaluated at cell centres, polygons uniform over
/// their cells). `target == "any"` gives the uniform distribution over all cells. Throws
/// InvalidArgument when the target has no prior (or all its mass falls outside the map).
std::vector<double> target_distribution(const MapGeometry& grid, const SemanticMap& semantics,
                                        std::string_view target);

}  // namespace qaview::world

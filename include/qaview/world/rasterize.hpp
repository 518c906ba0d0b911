#pragma once
/// @file
/// Rasterisation of annotations onto the cells of M2D.
///
/// A cell belongs to an area when its centre does, by exactly the rule of contains() in
/// geometry.hpp (even-odd, half-open edges): location_mask(grid, l)[grid.index(cx, cy)] == 1
/// if and only if contains(l.area, grid.cell_center(cx, cy)). Polygons are scanned row by row
/// within their bounding box, so the cost is O(rows of the box × edges + cells filled). A rotated
/// grid (MapGeometry::yaw != 0) is scanned in its axis-aligned frame (MapGeometry::to_aligned):
/// the rule then holds up to the rounding of that rotation (centres within ~1e-12 m of an edge).

#include <cstdint>
#include <string_view>
#include <vector>

#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::world {

/// One byte per cell (row-major, cy = 0 first, as OccupancyMap): 1 when the cell centre lies in
/// the location's area, else 0. Throws InvalidArgument on an empty grid or a resolution <= 0.
std::vector<std::uint8_t> location_mask(const MapGeometry& grid, const Location& location);

/// The same for any polygons (e.g. a furniture footprint).
std::vector<std::uint8_t> polygon_mask(const MapGeometry& grid, const MultiPolygon& area);

/// The cells (cx, cy) whose centres lie in the polygons, in row-major order (cy = 0 first).
std::vector<Eigen::Vector2i> cells_inside(const MapGeometry& grid, const MultiPolygon& area);

/// Per-cell probability of target `target` (row-major, cy = 0 first), summing to 1 over the map:
/// the weighted mixture of its priors, restricted to the map and renormalised. Each prior carries
/// mass `weight` over the whole (unbounded) cell lattice:
/// - a Point prior is a Gaussian evaluated at cell centres, truncated at 4 sigma on each axis and
///   normalised over its window (so a sigma far below the cell size still puts its mass on the
///   nearest cells); cells of the window outside the map take their share with them;
/// - a Polygon prior is uniform over the lattice cells whose centres it contains (the share of
///   cells outside the map is dropped); a polygon holding no cell centre puts its weight on the
///   cell holding its vertex mean.
/// `target == "any"` gives the uniform distribution over all cells. Throws InvalidArgument when
/// the target has no prior, all its mass falls outside the map, or the grid is invalid.
std::vector<double> target_distribution(const MapGeometry& grid, const SemanticMap& semantics, std::string_view target);

}  // namespace qaview::world

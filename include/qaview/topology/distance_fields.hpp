#pragma once
/// @file
/// Distance fields of an occupancy map used by the place potentials: the distance d_O to the
/// nearest obstacle, the Voronoi skeleton (medial axis) of the free space, and the distance d_C to
/// that skeleton.
///
/// A free cell lies on the skeleton when the nearest obstacles of it and of a 4-neighbour are far
/// apart, it is the farther of the two from obstacles, and it is farther than
/// `min_voronoi_dist_m` from obstacles; the skeleton is thinned to one cell and pruned of spurs
/// shorter than `min_spur_length_m`. The algorithms (Felzenszwalb–Huttenlocher EDT, Zhang–Suen
/// thinning): docs/design/topology.md.
///
/// Distances are between cell centres, in metres. Obstacles are occupied AND unknown cells;
/// everything outside the grid counts as unknown, so the grid border is an obstacle too.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>
#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"

#include "qaview/world/occupancy_map.hpp"

namespace qaview::topology {

/// Options of the Voronoi skeleton.
struct SkeletonOptions {
  /// Cells closer than this to an obstacle are never on the skeleton (the original's
  /// `min_voronoi_dist`), metres, >= 0.
  double min_voronoi_dist_m = 0.25;  // [0, 100] m
  /// Spurs (a branch from an end point to a junction) shorter than this are pruned, metres, >= 0.
  double min_spur_length_m = 1.0;  // [0, 100] m

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// The exact squared Euclidean distance transform of a binary grid.
struct SquaredDistanceTransform {
  /// Squared distance in cells² from each cell centre to the nearest site centre; +inf when the
  /// grid has no site (and no border site).
  std::vector<double> squared_distance;
  /// Column and row of the nearest site (the nearest-site or feature transform); -1, width or
  /// height for the virtual border outside the grid (only with `border_is_site`), INT32_MIN when
  /// there is no site. Filled only when requested.
  std::vector<std::int32_t> nearest_x, nearest_y;
};

/// Exact squared EDT of the `sites` mask (row-major, width × height, non-zero = site), in O(cells).
/// @param border_is_site treat every cell just outside the grid as a site.
/// @param with_nearest also compute the nearest-site (feature) transform.
/// Throws InvalidArgument when the sizes disagree.
SquaredDistanceTransform squared_distance_transform(int width, int height, const std::vector<std::uint8_t>& sites,
                                                    bool border_is_site = false, bool with_nearest = false);

/// The obstacle and skeleton distance fields of a map.
struct DistanceFields {
  world::MapGeometry geometry;
  /// Obstacle cells (occupied or unknown): 1, free cells: 0.
  std::vector<std::uint8_t> obstacle;
  /// d_O: metres from each cell centre to the nearest obstacle cell centre (0 on obstacles).
  std::vector<float> obstacle_distance;
  /// Skeleton cells of the free space: 1, others 0.
  std::vector<std::uint8_t> skeleton;
  /// d_C: metres from each cell centre to the nearest skeleton cell centre
  /// (+inf when the skeleton is empty).
  std::vector<float> skeleton_distance;
};

/// Computes d_O, the skeleton and d_C of `map`. Throws InvalidArgument naming the field of
/// invalid options, and qaview::Cancelled when `progress` asks (polled between the passes).
DistanceFields compute_distance_fields(const world::OccupancyMap& map, const SkeletonOptions& options = {},
                                       const Progress& progress = {});

/// The obstacle mask of `map` (occupied or unknown = 1) and d_O in metres, without the skeleton.
/// Used where only clearance matters (statistics).
std::vector<float> obstacle_distance_field(const world::OccupancyMap& map);

}  // namespace qaview::topology

#pragma once
/// @file
/// Quality statistics of a topological map on its occupancy map, so that any map (qaview's or
/// the original system's) can be checked the same way.

#include <cstddef>
#include <string>
#include "qaview/core/validation.hpp"

#include "qaview/topology/topological_map.hpp"
#include "qaview/world/occupancy_map.hpp"

namespace qaview::topology {

/// Thresholds of compute_stats(); defaults are the original system's parameters.
struct StatsOptions {
  double robot_radius_m = 0.3;     ///< r: a place closer than this to an obstacle violates clearance, metres, > 0
  double min_spacing_m = 1.0;      ///< places closer than this to each other violate spacing, metres, > 0
  double coverage_radius_m = 1.5;  ///< a cell is covered when a place is within this distance, metres, > 0

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Statistics of a topological map (distances in metres).
struct TopologyStats {
  std::size_t places = 0;
  double min_nn_distance_m = 0;     ///< smallest nearest-neighbour distance between places (0 with < 2 places)
  double median_nn_distance_m = 0;  ///< median nearest-neighbour distance
  /// Free cells farther than r from obstacles (d_O > r + 1 µm, obstacles = occupied or unknown cells).
  std::size_t coverable_cells = 0;
  /// Of those, the cells whose centre is within coverage_radius_m of a place.
  std::size_t covered_cells = 0;
  double coverage = 0;                   ///< covered_cells / coverable_cells (0 when none)
  std::size_t clearance_violations = 0;  ///< places outside the map, on a non-free cell, or with d_O < r
  std::size_t spacing_violations = 0;    ///< places with another place closer than min_spacing_m
  std::size_t violating_places = 0;      ///< places violating either
  double violation_fraction = 0;         ///< violating_places / places (0 without places)
};

/// Computes the statistics of `topomap` on `map` (a place's d_O is that of the cell containing
/// it; distances between places are exact). Throws InvalidArgument naming the field of invalid
/// options.
TopologyStats compute_stats(const TopologicalMap& topomap, const world::OccupancyMap& map,
                            const StatsOptions& options = {});

/// The statistics as human-readable lines ("places: 337", ...).
std::string format_stats(const TopologyStats& stats);

}  // namespace qaview::topology

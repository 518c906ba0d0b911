#pragma once
/// @file
/// One call from an occupancy map to a topological map: distance fields, skeleton, potentials,
/// Gibbs sampling of the places, viewpoints and adjacency.

#include <string>
#include <vector>
#include "qaview/core/validation.hpp"

#include "qaview/core/progress.hpp"
#include "qaview/topology/distance_fields.hpp"
#include "qaview/topology/gibbs_sampler.hpp"
#include "qaview/topology/potentials.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/world/occupancy_map.hpp"

namespace qaview::topology {

/// Options of build_topological_map().
struct TopomapOptions {
  GibbsOptions gibbs;              ///< the model and the sampler
  int views_per_place = 12;        ///< viewpoints per place, yaws k · 360° / n, k = 0..n-1; [1, 360]
  double max_edge_length_m = 2.5;  ///< places this close (metres, [0.01, 1000]) that see each other are adjacent
  std::string id;                  ///< map id written to the output (e.g. the map file's stem); UTF-8

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Wall-clock seconds spent in each stage.
struct TopomapTimings {
  double fields_s = 0;      ///< d_O, skeleton, d_C
  double potentials_s = 0;  ///< φ maps and the candidate region
  double sampling_s = 0;    ///< Gibbs sweeps
  double map_s = 0;         ///< places, viewpoints, adjacency
  double total_s() const noexcept { return fields_s + potentials_s + sampling_s + map_s; }
};

/// Everything computed on the way, for pictures and diagnostics.
struct TopomapResult {
  DistanceFields fields;
  PotentialMaps potentials;
  std::vector<std::uint8_t> region;  ///< candidate cells (see candidate_region())
  SampleResult sample;
  TopologicalMap map;
  TopomapTimings timings;
};

/// Builds the topological map of `map`. Progress stages: "distance fields", "sampling",
/// "viewpoints". Throws InvalidArgument naming the parameter (bad options or seed), Cancelled.
TopomapResult build_topological_map(const world::OccupancyMap& map, const TopomapOptions& options,
                                    const Progress& progress = {});

/// Places at the centres of the given cells (ids 1.. in order), each with `views_per_place`
/// viewpoints (ids 1.. over the whole map, yaw k · 2π / n in the grid's frame: a rotated map's
/// views turn with it, geometry.yaw + k · 2π / n wrapped to [0, 2π)).
TopologicalMap make_places(const world::MapGeometry& geometry, const std::vector<std::size_t>& cells,
                           int views_per_place, const std::string& id);

/// True when every cell the segment a–b passes through (map-frame metres) is free.
bool line_of_sight(const world::OccupancyMap& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// Undirected edges between places at most `max_length_m` apart with line of sight through free
/// cells, ordered by (a, b). Throws InvalidArgument for a length outside [0.01, 1000] m or a place
/// outside [-1e6, 1e6] m, qaview::Cancelled when `progress` asks.
std::vector<Edge> connect_places(const std::vector<Place>& places, const world::OccupancyMap& map, double max_length_m,
                                 const Progress& progress = {});

}  // namespace qaview::topology

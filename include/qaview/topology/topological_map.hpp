#pragma once
/// @file
/// The topological map: places, their viewpoints, and adjacency between places.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace qaview::topology {

/// A camera pose candidate: a place and a yaw. Map frame, metres and radians.
struct Viewpoint {
  int id = 0;           ///< unique within the map
  int place_id = 0;     ///< the place it belongs to
  double x = 0, y = 0;  ///< map-frame position of the robot, metres
  double theta = 0;     ///< yaw, radians, counter-clockwise from +x
};

/// A place: a position with its viewpoints.
struct Place {
  int id = 0;
  Eigen::Vector2d position{0, 0};  ///< map-frame metres
  std::vector<Viewpoint> views;
};

/// An undirected edge between two places (ids).
struct Edge {
  int a = 0, b = 0;
  double length_m = 0;
};

/// Why an edge is invalid (both readers refuse it): a self-loop (a == b) or a negative or NaN
/// length; std::nullopt when valid.
std::optional<std::string> edge_problem(const Edge& e);

/// Places with their viewpoints and adjacency.
struct TopologicalMap {
  std::string id;             ///< map id, e.g. the metric map's name
  std::string metric_map_id;  ///< the occupancy map it was made for
  std::vector<Place> places;
  std::vector<Edge> edges;

  /// All viewpoints of all places, in place order.
  std::vector<Viewpoint> viewpoints() const;
};

/// Loads the original system's YAML (`id`, `places: [{id, metric_map_id, views: [{id, x, y,
/// theta}]}]`), which is also qaview's YAML format (qaview adds optional place `x`, `y` and an
/// `edges` list; docs/formats/topological-map.md). Throws FormatError naming the file and the
/// place/view at fault.
TopologicalMap load_topological_map(const std::filesystem::path& path);

/// Writes the YAML format above, atomically.
void save_topological_map(const TopologicalMap& map, const std::filesystem::path& path);

}  // namespace qaview::topology

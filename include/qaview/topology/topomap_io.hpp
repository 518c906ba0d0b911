#pragma once
/// @file
/// Other output formats of the topological map: qaview's JSON and the nav2 route-server GeoJSON
/// graph. (The original system's YAML is in topological_map.hpp.)

#include <filesystem>
#include <string>

#include "qaview/topology/topological_map.hpp"

namespace qaview::topology {

/// JSON form of the map: `{"id", "metric_map_id", "frame": "map", "places": [{"id", "x", "y",
/// "views": [{"id", "x", "y", "theta"}]}], "edges": [{"a", "b", "length"}]}` (metres, radians;
/// docs/formats/topological-map.md).
std::string to_json(const TopologicalMap& map);

/// Parses to_json()'s form back; throws FormatError naming `file` and the element at fault.
TopologicalMap from_json(const std::string& text, const std::string& file = "<string>");

/// The adjacency as a nav2_route GeoJSON graph (a top-level `"frame": "map"`): one Point feature
/// per place (node id = place id) and two MultiLineString features per edge, one per direction,
/// cost = length in metres, every id unique as nav2_route requires. The feature properties:
/// docs/formats/topological-map.md.
std::string to_route_geojson(const TopologicalMap& map);

/// Reads a topological map by its extension: `.json` is qaview's JSON (from_json()), anything else
/// the YAML of load_topological_map(). Throws IoError (missing, not a regular file, unreadable)
/// and FormatError naming the file and the element at fault.
TopologicalMap read_topological_map(const std::filesystem::path& path);

/// Writes to_json() to `path`, atomically.
void save_topological_map_json(const TopologicalMap& map, const std::filesystem::path& path);
/// Writes to_route_geojson() to `path`, atomically.
void save_route_geojson(const TopologicalMap& map, const std::filesystem::path& path);

}  // namespace qaview::topology

#pragma once
/// @file
/// MS: semantic annotations of the building, read from GeoJSON in map-frame metres.
///
/// The file is a GeoJSON FeatureCollection with a top-level `"frame": "map"` member (GIS tools
/// read unlabelled GeoJSON as WGS84, so the frame is required). Each feature has
/// `properties.kind`:
/// - `location` (IMDF: unit): Polygon or MultiPolygon; `id` (symbol l), `names`, `category`,
///   `accessible` (default true: false means the robot may look in but not enter);
/// - `target`: a Point with `sigma_m` (2D Gaussian) or a Polygon (uniform); `target` (symbol t),
///   `weight` (default 1);
/// - `structure` (IMDF: opening for doors/windows, fixture for furniture): LineString or Polygon;
///   `structure` = wall | window | door | furniture; optional `height_m`; `state` open|closed
///   for doors (default open); optional `class` for furniture (e.g. `desk`, `whiteboard`).
/// The full format is documented in the README ("Semantic map").

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "qaview/world/geometry.hpp"

namespace qaview::world {

/// A named region of the building: a room, a corridor, an area (the symbol l of a descriptor).
struct Location {
  std::string id;                  ///< symbol, e.g. `cse101`; unique in a SemanticMap
  std::vector<std::string> names;  ///< human names, e.g. "Mike's office", "room 101"
  std::string category;            ///< e.g. `office`, `lab`, `kitchen`, `corridor`
  bool accessible = true;          ///< false: the robot may look in but not enter
  MultiPolygon area;               ///< map-frame metres
};

/// Where a target symbol (person, food, stapler, ...) is likely to be.
struct TargetPrior {
  std::string target;  ///< target symbol t
  double weight = 1.0; ///< relative weight among the priors of the same target, > 0
  /// Either a 2D Gaussian (point + sigma_m) ...
  std::optional<Eigen::Vector2d> point;
  double sigma_m = 0.5;  ///< standard deviation in metres, > 0 (Gaussian form only)
  /// ... or a uniform distribution over a polygon.
  std::optional<Polygon> polygon;
};

/// Kinds of built structure that shape the 3D prior.
enum class StructureKind { Wall, Window, Door, Furniture };

/// A wall, window, door or piece of furniture.
struct Structure {
  StructureKind kind = StructureKind::Wall;
  std::string id;                      ///< feature id if any
  std::string object_class;            ///< furniture class (`desk`, `table`, `whiteboard`, ...); may be empty
  std::optional<double> height_m;      ///< explicit height; default from the prior's class table
  bool open = true;                    ///< doors: `state` = open (true) or closed
  std::optional<LineString> line;      ///< LineString geometry ...
  std::optional<Polygon> polygon;      ///< ... or Polygon geometry
};

/// The annotations of a building.
struct SemanticMap {
  std::string frame = "map";
  std::vector<Location> locations;
  std::vector<TargetPrior> targets;
  std::vector<Structure> structures;

  /// The location with the given id, or nullptr.
  const Location* find_location(std::string_view id) const noexcept;
  /// Distinct target symbols with at least one prior, sorted.
  std::vector<std::string> target_symbols() const;
};

/// Loads a GeoJSON semantic map. Validates everything (with CGAL: simple rings, holes inside,
/// finite coordinates, unique location ids, known kinds) and throws FormatError naming the file
/// and `features[i]` (with the feature id) at fault.
SemanticMap load_semantic_map(const std::filesystem::path& path);

/// Parses a GeoJSON semantic map from a string; `source` names it in errors.
SemanticMap parse_semantic_map(std::string_view geojson, const std::string& source = "<string>");

/// Writes a semantic map as GeoJSON (atomically); load_semantic_map() reads it back equal.
void save_semantic_map(const SemanticMap& map, const std::filesystem::path& path);

/// Reads the original system's single-region YAML (`coordinates: [[x, y], ...]`, map-frame metres)
/// as a location with the given id (default: the file stem).
Location load_region_yaml(const std::filesystem::path& path, std::string id = {});

}  // namespace qaview::world

#pragma once
/// @file
/// MS: semantic annotations of the building, read from GeoJSON in map-frame metres.
///
/// The file is a GeoJSON FeatureCollection in map-frame metres with a top-level `"frame": "map"`
/// member (GIS tools read unlabelled GeoJSON as WGS84, so the frame is required); each feature's
/// `properties.kind` is `location`, `target` or `structure`. Geometry is validated on load and
/// normalised (outer rings CCW, holes CW). The format, the validation rules and the mapping to
/// IMDF names: docs/formats/semantic-map.md.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "qaview/core/progress.hpp"
#include "qaview/world/geometry.hpp"
#include "qaview/world/occupancy_map.hpp"

namespace qaview::world {

/// A named region of the building: a room, a corridor, an area (the symbol l of a descriptor).
struct Location {
  std::string id;                  ///< symbol, e.g. `cse101`; unique in a SemanticMap
  std::vector<std::string> names;  ///< human names, e.g. "Mike's office", "room 101"
  std::string category;            ///< e.g. `office`, `lab`, `kitchen`, `corridor`
  bool accessible = true;          ///< false: the robot may look in but not enter
  MultiPolygon area;               ///< map-frame metres
  friend bool operator==(const Location&, const Location&) = default;
};

/// Where a target symbol (person, food, stapler, ...) is likely to be.
struct TargetPrior {
  std::string target;   ///< target symbol t
  double weight = 1.0;  ///< relative weight among the priors of the same target, > 0
  /// Either a 2D Gaussian (point + sigma_m) ...
  std::optional<Eigen::Vector2d> point;
  double sigma_m = 0.5;  ///< standard deviation in metres, > 0 (Gaussian form only)
  /// ... or a uniform distribution over a polygon.
  std::optional<Polygon> polygon;
  friend bool operator==(const TargetPrior&, const TargetPrior&) = default;
};

/// Kinds of built structure that shape the 3D prior.
enum class StructureKind { Wall, Window, Door, Furniture };

/// A wall, window, door or piece of furniture.
struct Structure {
  StructureKind kind = StructureKind::Wall;
  std::string id;                  ///< feature id if any
  std::string object_class;        ///< furniture class (`desk`, `table`, `whiteboard`, ...); may be empty
  std::optional<double> height_m;  ///< explicit height; default from the prior's class table
  bool open = true;                ///< doors: `state` = open (true) or closed
  std::optional<LineString> line;  ///< LineString geometry ...
  std::optional<Polygon> polygon;  ///< ... or Polygon geometry
  friend bool operator==(const Structure&, const Structure&) = default;
};

/// The GeoJSON name of a structure kind: `wall`, `window`, `door` or `furniture`.
std::string_view structure_kind_name(StructureKind kind) noexcept;

/// The annotations of a building.
struct SemanticMap {
  std::string frame = "map";
  std::vector<Location> locations;
  std::vector<TargetPrior> targets;
  std::vector<Structure> structures;

  /// The location with the given id, or nullptr.
  const Location* find_location(std::string_view id) const noexcept;
  /// False when `p` (map frame) lies inside a location marked `accessible: false` (the robot looks
  /// into it from outside, never drives there).
  bool accessible_at(const Eigen::Vector2d& p) const;
  /// Distinct target symbols with at least one prior, sorted.
  std::vector<std::string> target_symbols() const;
  friend bool operator==(const SemanticMap&, const SemanticMap&) = default;
};

/// Largest coordinate magnitude accepted, in metres (1000 km): anything larger is a unit or
/// frame mistake (e.g. WGS84 degrees ×1e7, or millimetres of a projected CRS). The same bound as
/// the occupancy map's (kMaxCoordinate).
inline constexpr double kMaxCoordinateM = kMaxCoordinate;

/// Loads a GeoJSON semantic map. Validates everything (with CGAL: simple rings, holes inside,
/// finite coordinates, unique location ids, known kinds) and throws FormatError naming the file
/// and `features[i]` (with the feature id) at fault, IoError when the file cannot be read.
/// Rings are normalised to outer counter-clockwise, holes clockwise (either input orientation
/// is accepted); consecutive repeated vertices are dropped.
SemanticMap load_semantic_map(const std::filesystem::path& path);

/// Parses a GeoJSON semantic map from a string; `source` names it in errors. Throws as
/// load_semantic_map (also for JSON nested deeper than 64 levels or a string over 1 MiB), and
/// Cancelled when `progress` is (checked every few hundred features).
SemanticMap parse_semantic_map(std::string_view geojson, const std::string& source = "<string>",
                               const Progress& progress = {});

/// Serialises a semantic map as GeoJSON text (one feature per line; locations, then targets, then
/// structures). Throws InvalidArgument when the map would not load back (e.g. an invalid polygon),
/// Cancelled when `progress` is.
std::string format_semantic_map(const SemanticMap& map, const Progress& progress = {});

/// Writes a semantic map as GeoJSON (atomically); load_semantic_map() reads it back equal when
/// its rings are normalised (as every loaded map is). Throws as format_semantic_map, IoError.
void save_semantic_map(const SemanticMap& map, const std::filesystem::path& path);

/// Checks that every annotation lies inside or overlaps the map's extent
/// [origin, origin + size · resolution] (of the grid's frame: rotated by the map's yaw): a location or polygon shares a
/// point with it, a line touches it, a Gaussian target's centre lies within 4 sigma of it. Throws FormatError naming
/// `source` (the GeoJSON file) and the annotation, e.g. `locations[3] (id 'cse101')`,
/// `targets[0] (target 'person')`, `structures[5]`.
void check_inside(const SemanticMap& map, const MapGeometry& grid, const std::string& source = "<semantic map>");

/// Reads the original system's single-region YAML (`coordinates: [[x, y], ...]`, map-frame metres,
/// closing vertex repeated or not; optional `type`, e.g. `dimension`) as a location with the given
/// id (default: the file stem), validated and normalised like a GeoJSON polygon. Throws
/// FormatError naming the file and the key or `coordinates[i]` at fault, IoError.
Location load_region_yaml(const std::filesystem::path& path, std::string id = {});

/// Reads one location from a region file, by extension: a GeoJSON semantic map (`.geojson`,
/// `.json`: its location `id`, or its only location when `id` is empty) or the original system's
/// region YAML (load_region_yaml(), named `id`). Throws InvalidArgument naming `location` when the
/// GeoJSON has no location `id`, or several and no `id`; FormatError / IoError as the loaders.
Location load_region(const std::filesystem::path& path, const std::string& id = {});

}  // namespace qaview::world

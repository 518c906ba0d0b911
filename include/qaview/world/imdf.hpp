#pragma once
/// @file
/// IMDF floor plans (OGC 20-094, the Indoor Mapping Data Format) as qaview semantic maps: one
/// level of an IMDF archive, given in WGS84, converted into the map frame through an anchor.
/// Format of the anchor and the rules of the conversion: docs/formats/imdf-import.md.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "qaview/core/progress.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::world {

/// A WGS84 position, degrees (IMDF's coordinate order: longitude first).
struct GeoPoint {
  double lon_deg = 0;
  double lat_deg = 0;
};

/// One point known in both frames.
struct AnchorPair {
  Eigen::Vector2d map{0, 0};  ///< map-frame metres
  GeoPoint wgs84;
};

/// How WGS84 maps onto the map frame: two or more point pairs (fitted as a similarity: rotation,
/// uniform scale, translation), or a georeference (the WGS84 position of map point `origin_map`
/// and the map's rotation). Read by load_imdf_anchor().
struct ImdfAnchor {
  std::vector<AnchorPair> pairs;  ///< the pair form: >= 2 pairs; empty for the georeference form
  bool georeferenced = false;     ///< the georeference form
  GeoPoint origin;                ///< georeference: the WGS84 position of `origin_map`
  Eigen::Vector2d origin_map{0, 0};
  double rotation_deg = 0;  ///< georeference: the map's x axis, degrees counter-clockwise from east, [-360, 360]
  /// Largest distance, metres, between a pair's map point and where the fit puts its WGS84 point;
  /// a larger residual is an error (a wrong pair, or a map that is not metric). > 0.
  double max_residual_m = 0.25;
  std::string source = "<anchor>";  ///< names the anchor in errors (its file)

  /// std::nullopt when valid, else the field at fault: `pairs` (fewer than 2 and no
  /// georeference, or both forms), `pairs[i].wgs84` (longitude in [-180, 180], latitude in
  /// (-90, 90), finite), `max_residual_m`, `rotation_deg`.
  Validation validate() const;
};

/// Reads an anchor YAML (docs/formats/imdf-import.md). Throws FormatError naming the file and key,
/// IoError.
ImdfAnchor load_imdf_anchor(const std::filesystem::path& path);

/// The fitted map-frame transform: map = scale · R(rotation) · e + translation, where e are
/// metres east / north of a transverse Mercator projection (PROJ, WGS84 ellipsoid, scale 1)
/// centred at (lon0, lat0).
struct AnchorFit {
  double lon0_deg = 0, lat0_deg = 0;
  double scale = 1;
  double rotation_rad = 0;
  Eigen::Vector2d translation{0, 0};
  double rms_residual_m = 0;  ///< over the pairs (0 for two pairs or a georeference)
  double max_residual_m = 0;
  std::size_t worst_pair = 0;  ///< the pair of max_residual_m
};

/// Fits the anchor. Throws FormatError(anchor.source, "pairs", ...) when the pairs' WGS84 points
/// coincide, the fitted scale is outside [0.5, 2] (both frames are metres: a map that is not, or
/// pairs that do not match) or the residual exceeds anchor.max_residual_m, and for an invalid
/// anchor.
AnchorFit fit_anchor(const ImdfAnchor& anchor);

/// Counts of what import_imdf() converted.
struct ImdfImportStats {
  std::size_t units = 0;          ///< locations written
  std::size_t unnamed_units = 0;  ///< of those, without a name (symbol from the category)
  std::size_t openings = 0;       ///< doors written
  std::size_t fixtures = 0;       ///< furniture / wall structures written
  std::size_t other_levels = 0;   ///< features of other levels, skipped
  std::size_t dropped_names = 0;  ///< names already used by an earlier unit (names are unique in D)
};

/// One converted level.
struct ImdfImport {
  SemanticMap map;                       ///< map-frame metres, validated as a loaded semantic map is
  std::vector<LocationEntry> locations;  ///< the knowledge base's location rows, one per unit
  AnchorFit fit;
  ImdfImportStats stats;
};

/// Converts level `level_id` of the IMDF archive in folder `dir` (level.geojson and unit.geojson
/// required, opening.geojson and fixture.geojson optional): units become locations (symbol from
/// the name, names from `name` and `alt_name`, IMDF category), openings open doors, fixtures
/// furniture (category `wall`: walls). Throws IoError for a missing or unreadable file;
/// FormatError naming the file and `features[i] (id '…')` and member for bad features (an id
/// another feature of the archive has, a ring without area, an id, name or category longer than
/// 1024 bytes), a feature whose level_id is not a level of level.geojson, a level_id that
/// level.geojson does not hold, a level without units, JSON nested deeper than 64 levels;
/// anchor errors as fit_anchor(); Cancelled.
ImdfImport import_imdf(const std::filesystem::path& dir, const std::string& level_id, const ImdfAnchor& anchor,
                       const Progress& progress = {});

/// The rows as a `locations.csv` of the knowledge base (header `symbol,category,names`, names
/// separated by `;`, RFC 4180 quoting), read back by read_knowledge_base_csv().
std::string format_locations_csv(const std::vector<LocationEntry>& locations);

}  // namespace qaview::world

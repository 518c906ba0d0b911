// One level of an IMDF archive as a qaview semantic map and knowledge-base location rows.
#include "qaview/world/imdf.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/detail/json_input.hpp"
#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"
#include "world/detail/local_projection.hpp"

namespace qaview::world {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

/// The longest id, name or category taken from an archive, bytes (a name is a few words).
constexpr std::size_t kMaxTextBytes = 1024;

/// One IMDF feature file: its features, and how to name them in errors.
struct FeatureFile {
  std::string file;
  json features = json::array();

  [[noreturn]] void fail(std::size_t i, const std::string& member, const std::string& what) const {
    std::string where = "features[" + std::to_string(i) + "]";
    const json& f = features[i];
    if (f.is_object() && f.contains("id") && f["id"].is_string()) where += " (id '" + f["id"].get<std::string>() + "')";
    throw FormatError(file, member.empty() ? where : where + ": " + member, what);
  }
};

/// Reads `dir/name`; an absent optional file is an empty collection.
FeatureFile read_features(const fs::path& dir, const std::string& name, const std::string& feature_type, bool required,
                          const Progress& progress) {
  FeatureFile out;
  const fs::path path = dir / name;
  out.file = path.string();
  if (!required && !fs::exists(path)) return out;
  json doc = qaview::detail::parse_json(qaview::detail::read_text_file(path), out.file, {}, progress);
  if (!doc.is_object() || doc.value("type", "") != "FeatureCollection")
    throw FormatError(out.file, "type", "must be an IMDF FeatureCollection");
  if (!doc.contains("features") || !doc["features"].is_array())
    throw FormatError(out.file, "features", "must be an array");
  out.features = std::move(doc["features"]);
  std::map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < out.features.size(); ++i) {
    const json& f = out.features[i];
    if (!f.is_object() || f.value("type", "") != "Feature") out.fail(i, "type", "must be a GeoJSON Feature");
    if (!f.contains("id") || !f["id"].is_string() || f["id"].get<std::string>().empty())
      out.fail(i, "id", "must be a non-empty string (IMDF ids are UUIDs)");
    if (f["id"].get_ref<const std::string&>().size() > kMaxTextBytes)
      out.fail(i, "id", "longer than " + std::to_string(kMaxTextBytes) + " bytes");
    if (const auto [at, fresh] = ids.emplace(f["id"].get<std::string>(), i); !fresh)
      out.fail(i, "id", "duplicate feature id (features[" + std::to_string(at->second) + "] has it too)");
    if (f.contains("feature_type") && f["feature_type"] != feature_type)
      out.fail(i, "feature_type", "must be '" + feature_type + "' in " + name);
    if (!f.contains("properties") || !f["properties"].is_object()) out.fail(i, "properties", "must be an object");
  }
  return out;
}

/// The strings of an IMDF LABELS object ({"en": "Room 101", ...}): the language tags in order,
/// `en` first (null or absent: none).
std::vector<std::string> labels(const FeatureFile& in, std::size_t i, const char* key) {
  const json& p = in.features[i]["properties"];
  if (!p.contains(key) || p[key].is_null()) return {};
  if (!p[key].is_object()) in.fail(i, std::string("properties.") + key, "must be a LABELS object or null");
  std::vector<std::string> out;
  std::map<std::string, std::string> rest;
  for (const auto& [lang, v] : p[key].items()) {
    if (!v.is_string()) in.fail(i, std::string("properties.") + key + "." + lang, "must be a string");
    if (v.get_ref<const std::string&>().size() > kMaxTextBytes)
      in.fail(i, std::string("properties.") + key + "." + lang,
              "longer than " + std::to_string(kMaxTextBytes) + " bytes (" +
                  std::to_string(v.get_ref<const std::string&>().size()) + ")");
    if (lang == "en")
      out.push_back(v.get<std::string>());
    else
      rest[lang] = v.get<std::string>();
  }
  for (const auto& [lang, v] : rest) out.push_back(v);
  return out;
}

std::string category(const FeatureFile& in, std::size_t i) {
  const json& p = in.features[i]["properties"];
  if (!p.contains("category") || p["category"].is_null()) return {};
  if (!p["category"].is_string()) in.fail(i, "properties.category", "must be a string");
  if (p["category"].get_ref<const std::string&>().size() > kMaxTextBytes)
    in.fail(i, "properties.category", "longer than " + std::to_string(kMaxTextBytes) + " bytes");
  return p["category"].get<std::string>();
}

/// A knowledge-base name: trimmed, control characters dropped, `;` (D's list separator) as `,`.
std::string clean_name(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) continue;
    out += c == ';' ? ',' : c;
  }
  const auto b = out.find_first_not_of(" \t"), e = out.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : out.substr(b, e - b + 1);
}

/// A symbol from a name: lower-case ASCII letters and digits, other runs as one `_`.
std::string slug(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) && u < 0x80)
      out += static_cast<char>(std::tolower(u));
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

/// The smallest area of a ring, square metres (1 cm²): less is a line or a point.
constexpr double kMinRingArea_m2 = 1e-4;

/// Converts WGS84 positions of one feature into the map frame.
class ToMap {
public:
  ToMap(const AnchorFit& fit) : fit_(fit), projection_({fit.lon0_deg, fit.lat0_deg}) {}

  Eigen::Vector2d point(const FeatureFile& in, std::size_t i, const json& pos, const std::string& where) const {
    if (!pos.is_array() || pos.size() < 2 || !pos[0].is_number() || !pos[1].is_number())
      in.fail(i, where, "must be a position [longitude, latitude]");
    const GeoPoint g{pos[0].get<double>(), pos[1].get<double>()};
    if (!std::isfinite(g.lon_deg) || std::abs(g.lon_deg) > 180 || !std::isfinite(g.lat_deg) ||
        std::abs(g.lat_deg) >= 90)
      in.fail(i, where, "is not a WGS84 longitude, latitude in degrees");
    return detail::apply_fit(fit_, projection_.forward(g));
  }

  /// A linear ring, without its closing position (qaview's rings are open).
  Ring ring(const FeatureFile& in, std::size_t i, const json& r, const std::string& where) const {
    if (!r.is_array() || r.size() < 4) in.fail(i, where, "a linear ring needs at least 4 positions (closed)");
    if (r.front() != r.back()) in.fail(i, where, "the ring is not closed (its first and last positions differ)");
    Ring out;
    for (std::size_t k = 0; k + 1 < r.size(); ++k)
      out.push_back(point(in, i, r[k], where + "[" + std::to_string(k) + "]"));
    double twice_area = 0;  // the shoelace formula, map frame
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Eigen::Vector2d& a = out[k];
      const Eigen::Vector2d& b = out[(k + 1) % out.size()];
      twice_area += a.x() * b.y() - a.y() * b.x();
    }
    if (!(std::abs(twice_area) / 2 >= kMinRingArea_m2))
      in.fail(i, where, "the ring has no area (its positions are repeated or on one line)");
    return out;
  }

  Polygon polygon(const FeatureFile& in, std::size_t i, const json& rings, const std::string& where) const {
    if (!rings.is_array() || rings.empty()) in.fail(i, where, "a polygon needs an outer ring");
    Polygon out;
    out.outer = ring(in, i, rings[0], where + "[0]");
    for (std::size_t k = 1; k < rings.size(); ++k)
      out.holes.push_back(ring(in, i, rings[k], where + "[" + std::to_string(k) + "]"));
    return out;
  }

  /// The polygons of a Polygon or MultiPolygon geometry.
  MultiPolygon area(const FeatureFile& in, std::size_t i) const {
    const json& g = in.features[i]["geometry"];
    if (!g.is_object()) in.fail(i, "geometry", "must be a Polygon or MultiPolygon");
    const std::string type = g.value("type", "");
    if (!g.contains("coordinates")) in.fail(i, "geometry.coordinates", "missing");
    if (type == "Polygon") return {polygon(in, i, g["coordinates"], "geometry.coordinates")};
    if (type != "MultiPolygon") in.fail(i, "geometry.type", "must be Polygon or MultiPolygon (got '" + type + "')");
    MultiPolygon out;
    for (std::size_t k = 0; k < g["coordinates"].size(); ++k)
      out.push_back(polygon(in, i, g["coordinates"][k], "geometry.coordinates[" + std::to_string(k) + "]"));
    if (out.empty()) in.fail(i, "geometry.coordinates", "a MultiPolygon needs a polygon");
    return out;
  }

  /// The lines of a LineString or MultiLineString geometry.
  std::vector<LineString> lines(const FeatureFile& in, std::size_t i) const {
    const json& g = in.features[i]["geometry"];
    if (!g.is_object()) in.fail(i, "geometry", "must be a LineString");
    const std::string type = g.value("type", "");
    const json& c = g.contains("coordinates") ? g["coordinates"] : json();
    const auto line = [&](const json& l, const std::string& where) {
      if (!l.is_array() || l.size() < 2) in.fail(i, where, "a LineString needs at least 2 positions");
      LineString out;
      for (std::size_t k = 0; k < l.size(); ++k)
        out.push_back(point(in, i, l[k], where + "[" + std::to_string(k) + "]"));
      return out;
    };
    if (type == "LineString") return {line(c, "geometry.coordinates")};
    if (type != "MultiLineString")
      in.fail(i, "geometry.type", "must be LineString or MultiLineString (got '" + type + "')");
    std::vector<LineString> out;
    for (std::size_t k = 0; k < c.size(); ++k)
      out.push_back(line(c[k], "geometry.coordinates[" + std::to_string(k) + "]"));
    return out;
  }

private:
  AnchorFit fit_;
  detail::LocalProjection projection_;
};

/// Whether feature i of `in` lies on `level` (a level of `levels`); throws for a level_id that
/// level.geojson does not hold.
bool on_level(const FeatureFile& in, std::size_t i, const std::set<std::string>& levels, const std::string& level,
              const std::string& level_file) {
  const json& p = in.features[i]["properties"];
  if (!p.contains("level_id") || !p["level_id"].is_string()) in.fail(i, "properties.level_id", "must be a level id");
  const std::string id = p["level_id"].get<std::string>();
  if (!levels.count(id)) in.fail(i, "properties.level_id", "'" + id + "' is not a level of " + level_file);
  return id == level;
}

}  // namespace

ImdfImport import_imdf(const fs::path& dir, const std::string& level_id, const ImdfAnchor& anchor,
                       const Progress& progress) {
  if (!fs::is_directory(dir)) throw IoError(dir.string(), "not a folder (an IMDF archive unpacked)");
  const FeatureFile level_file = read_features(dir, "level.geojson", "level", true, progress);
  std::set<std::string> levels;
  for (const auto& f : level_file.features) levels.insert(f["id"].get<std::string>());
  if (!levels.count(level_id))
    throw FormatError(
        level_file.file, "features",
        "no level with id '" + level_id + "' (the archive has " + std::to_string(levels.size()) + " levels)");
  const FeatureFile units = read_features(dir, "unit.geojson", "unit", true, progress);
  const FeatureFile openings = read_features(dir, "opening.geojson", "opening", false, progress);
  const FeatureFile fixtures = read_features(dir, "fixture.geojson", "fixture", false, progress);
  // IMDF ids are unique across the archive, not only in their file.
  std::map<std::string, std::string> ids;
  for (const FeatureFile* file : {&level_file, &units, &openings, &fixtures})
    for (std::size_t i = 0; i < file->features.size(); ++i) {
      const std::string& id = file->features[i]["id"].get_ref<const std::string&>();
      if (const auto [at, fresh] = ids.emplace(id, file->file); !fresh)
        file->fail(i, "id", "duplicate feature id (a feature of " + at->second + " has it too)");
    }

  ImdfImport out;
  out.fit = fit_anchor(anchor);
  const ToMap to_map(out.fit);

  std::set<std::string> symbols, names_taken;  // names_taken: lower-cased
  for (std::size_t i = 0; i < units.features.size(); ++i) {
    if ((i & 255U) == 0) progress.throw_if_cancelled();
    if (!on_level(units, i, levels, level_id, level_file.file)) {
      ++out.stats.other_levels;
      continue;
    }
    Location l;
    l.category = category(units, i);
    l.area = to_map.area(units, i);
    std::vector<std::string> names = labels(units, i, "name");
    for (auto& n : labels(units, i, "alt_name")) names.push_back(std::move(n));
    for (const auto& raw : names) {
      const std::string n = clean_name(raw);
      if (n.empty()) continue;
      if (!names_taken.insert(ascii_lower(n)).second) {
        ++out.stats.dropped_names;
        continue;
      }
      l.names.push_back(n);
    }
    std::string base = l.names.empty() ? std::string() : slug(l.names.front());
    if (base.empty()) {
      ++out.stats.unnamed_units;
      base = slug(l.category).empty() ? "unit" : slug(l.category);
    }
    l.id = base;
    for (int k = 2; symbols.count(l.id); ++k) l.id = base + "_" + std::to_string(k);
    symbols.insert(l.id);
    out.locations.push_back({l.id, l.category, l.names});
    out.map.locations.push_back(std::move(l));
    ++out.stats.units;
  }
  if (out.stats.units == 0) throw FormatError(units.file, "features", "no unit on level '" + level_id + "'");

  for (std::size_t i = 0; i < openings.features.size(); ++i) {
    if ((i & 255U) == 0) progress.throw_if_cancelled();
    if (!on_level(openings, i, levels, level_id, level_file.file)) {
      ++out.stats.other_levels;
      continue;
    }
    const auto names = labels(openings, i, "name");
    for (auto& line : to_map.lines(openings, i)) {
      Structure s;
      s.kind = StructureKind::Door;  // IMDF openings are passable: open doors
      s.open = true;
      if (!names.empty()) s.id = slug(names.front());
      s.line = std::move(line);
      out.map.structures.push_back(std::move(s));
      ++out.stats.openings;
    }
  }
  for (std::size_t i = 0; i < fixtures.features.size(); ++i) {
    if ((i & 255U) == 0) progress.throw_if_cancelled();
    if (!on_level(fixtures, i, levels, level_id, level_file.file)) {
      ++out.stats.other_levels;
      continue;
    }
    const std::string c = category(fixtures, i);
    for (auto& polygon : to_map.area(fixtures, i)) {
      Structure s;
      s.kind = c == "wall" ? StructureKind::Wall : StructureKind::Furniture;
      if (s.kind == StructureKind::Furniture && c != "furniture") s.object_class = c;  // `furniture`: the default row
      s.polygon = std::move(polygon);
      out.map.structures.push_back(std::move(s));
      ++out.stats.fixtures;
    }
  }
  progress.throw_if_cancelled();
  // Validated (and normalised) exactly as a loaded semantic map.
  // Errors name the converted map's features (locations first, then structures).
  out.map = parse_semantic_map(format_semantic_map(out.map, progress),
                               dir.string() + " (level '" + level_id + "' converted)", progress);
  return out;
}

std::string format_locations_csv(const std::vector<LocationEntry>& locations) {
  const auto field = [](const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out = "symbol,category,names\n";
  for (const auto& l : locations) {
    std::string names;
    for (std::size_t k = 0; k < l.names.size(); ++k) names += (k ? ";" : "") + l.names[k];
    out += field(l.symbol) + "," + field(l.category) + "," + field(names) + "\n";
  }
  return out;
}

}  // namespace qaview::world

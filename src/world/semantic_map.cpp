#include "qaview/world/semantic_map.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "core/detail/text_input.hpp"
#include "core/detail/yaml_fields.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"
#include "qaview/world/geometry.hpp"
#include "world/detail/polygon_validation.hpp"

namespace qaview::world {
namespace {

using json = nlohmann::json;

/// Where in the file we are, for error messages: the file and `features[i] (id 'x')`.
struct Context {
  const std::string& source;
  std::string where;

  [[noreturn]] void fail(const std::string& what) const { throw FormatError(source, where, what); }
};

/// A short rendering of a JSON value for messages (truncated).
std::string shown(const json& value) {
  std::string s = value.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// ---- reading positions and geometries --------------------------------------------------------

Eigen::Vector2d read_position(const Context& ctx, const json& value, const std::string& key) {
  if (!value.is_array() || value.size() < 2 || value.size() > 3) {
    ctx.fail(key + ": a position must be an array [x, y] (or [x, y, z]) of numbers, got " + shown(value));
  }
  Eigen::Vector2d p;
  for (int axis = 0; axis < 2; ++axis) {
    const json& c = value[static_cast<std::size_t>(axis)];
    if (!c.is_number()) ctx.fail(key + ": coordinate " + std::to_string(axis) + " is not a number: " + shown(c));
    const double v = c.get<double>();
    if (!std::isfinite(v)) ctx.fail(key + ": coordinate " + std::to_string(axis) + " is not finite");
    if (std::abs(v) > kMaxCoordinateM) {
      ctx.fail(key + ": coordinate " + format_number(v) + " exceeds " + format_number(kMaxCoordinateM) +
               " m in magnitude (map-frame metres expected, not degrees or millimetres)");
    }
    p[axis] = v;
  }
  if (value.size() == 3 && !value[2].is_number()) ctx.fail(key + ": coordinate 2 is not a number: " + shown(value[2]));
  return p;
}

/// Positions of a line or ring, consecutive repeats dropped.
std::vector<Eigen::Vector2d> read_positions(const Context& ctx, const json& value, const std::string& key) {
  if (!value.is_array()) ctx.fail(key + ": expected an array of positions, got " + shown(value));
  std::vector<Eigen::Vector2d> points;
  points.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Eigen::Vector2d p = read_position(ctx, value[i], key + "[" + std::to_string(i) + "]");
    if (points.empty() || points.back() != p) points.push_back(p);
  }
  return points;
}

Ring read_ring(const Context& ctx, const json& value, const std::string& key) {
  if (!value.is_array() || value.size() < 4) {
    ctx.fail(key + ": a linear ring needs at least 4 positions (closed, first = last)");
  }
  const Eigen::Vector2d first = read_position(ctx, value.front(), key + "[0]");
  const Eigen::Vector2d last = read_position(ctx, value.back(), key + "[" + std::to_string(value.size() - 1) + "]");
  if (first != last) ctx.fail(key + ": the ring is not closed (its first and last positions differ)");
  Ring ring = read_positions(ctx, value, key);
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  if (ring.size() < 3) {
    ctx.fail(key + ": a ring needs at least 3 distinct vertices (got " + std::to_string(ring.size()) + ")");
  }
  return ring;
}

Polygon read_polygon(const Context& ctx, const json& value, const std::string& key) {
  if (!value.is_array() || value.empty()) ctx.fail(key + ": a Polygon needs an array of rings (outer ring first)");
  Polygon polygon;
  polygon.outer = read_ring(ctx, value[0], key + "[0]");
  for (std::size_t i = 1; i < value.size(); ++i)
    polygon.holes.push_back(read_ring(ctx, value[i], key + "[" + std::to_string(i) + "]"));
  if (const std::string why = detail::polygon_problem(polygon); !why.empty()) ctx.fail(key + ": " + why);
  normalize_orientation(polygon);
  return polygon;
}

MultiPolygon read_multipolygon(const Context& ctx, const json& value, const std::string& key) {
  if (!value.is_array() || value.empty()) ctx.fail(key + ": a MultiPolygon needs an array of polygons");
  MultiPolygon polygons;
  for (std::size_t i = 0; i < value.size(); ++i)
    polygons.push_back(read_polygon(ctx, value[i], key + "[" + std::to_string(i) + "]"));
  if (const std::string why = detail::multipolygon_problem(polygons); !why.empty()) ctx.fail(key + ": " + why);
  return polygons;
}

LineString read_linestring(const Context& ctx, const json& value, const std::string& key) {
  LineString line = read_positions(ctx, value, key);
  if (line.size() < 2) ctx.fail(key + ": a LineString needs at least 2 distinct positions");
  return line;
}

const std::vector<std::string_view> kGeometryTypes = {"Point",   "MultiPoint",   "LineString",        "MultiLineString",
                                                      "Polygon", "MultiPolygon", "GeometryCollection"};

/// The geometry's type after checking it is a known GeoJSON type that `kind` accepts.
std::string geometry_type(const Context& ctx, const json& geometry, std::string_view kind,
                          const std::vector<std::string_view>& allowed) {
  if (!geometry.is_object()) ctx.fail("geometry: must be a GeoJSON geometry object, got " + shown(geometry));
  const auto type = geometry.find("type");
  if (type == geometry.end() || !type->is_string()) ctx.fail("geometry.type: missing or not a string");
  const std::string name = type->get<std::string>();
  if (std::find(kGeometryTypes.begin(), kGeometryTypes.end(), name) == kGeometryTypes.end()) {
    ctx.fail("geometry.type: unknown geometry type " + in_quotes(name));
  }
  if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : " or ") + std::string(a);
    ctx.fail("geometry.type: a " + std::string(kind) + " must be a " + list + ", not a " + name);
  }
  if (!geometry.contains("coordinates")) ctx.fail("geometry.coordinates: missing");
  return name;
}

// ---- reading properties ------------------------------------------------------------------------

/// Typed access to `properties`, naming the member in errors.
class Properties {
public:
  Properties(const Context& ctx, const json& properties) : ctx_(ctx), p_(properties) {}

  bool has(const char* key) const { return p_.contains(key) && !p_.at(key).is_null(); }

  std::optional<std::string> string(const char* key) const {
    if (!has(key)) return std::nullopt;
    const json& v = p_.at(key);
    if (!v.is_string()) ctx_.fail(member(key) + ": must be a string, got " + shown(v));
    return v.get<std::string>();
  }

  std::string required_symbol(const char* key) const {
    const auto s = string(key);
    if (!s) ctx_.fail(member(key) + ": missing");
    if (s->empty()) ctx_.fail(member(key) + ": must not be empty");
    return *s;
  }

  std::optional<double> positive(const char* key) const {
    if (!has(key)) return std::nullopt;
    const json& v = p_.at(key);
    if (!v.is_number()) ctx_.fail(member(key) + ": must be a number, got " + shown(v));
    const double d = v.get<double>();
    if (!std::isfinite(d) || d <= 0.0 || d > kMaxCoordinateM) {
      ctx_.fail(member(key) + ": must be a finite number > 0 and <= " + format_number(kMaxCoordinateM) + " (got " +
                shown(v) + ")");
    }
    return d;
  }

  std::optional<bool> boolean(const char* key) const {
    if (!has(key)) return std::nullopt;
    const json& v = p_.at(key);
    if (!v.is_boolean()) ctx_.fail(member(key) + ": must be true or false, got " + shown(v));
    return v.get<bool>();
  }

  std::vector<std::string> strings(const char* key) const {
    if (!has(key)) return {};
    const json& v = p_.at(key);
    if (!v.is_array()) ctx_.fail(member(key) + ": must be an array of strings, got " + shown(v));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string())
        ctx_.fail(member(key) + "[" + std::to_string(i) + "]: must be a string, got " + shown(v[i]));
      out.push_back(v[i].get<std::string>());
    }
    return out;
  }

  void forbid(const char* key, const std::string& why) const {
    if (has(key)) ctx_.fail(member(key) + ": " + why);
  }

private:
  static std::string member(const char* key) { return std::string("properties.") + key; }
  const Context& ctx_;
  const json& p_;
};

Location read_location(const Context& ctx, const json& geometry, const Properties& props, std::string id) {
  Location location;
  if (id.empty()) ctx.fail("properties.id: a location needs a non-empty id (its symbol, e.g. cse101)");
  location.id = std::move(id);
  location.names = props.strings("names");
  location.category = props.string("category").value_or("");
  location.accessible = props.boolean("accessible").value_or(true);
  const std::string type = geometry_type(ctx, geometry, "location", {"Polygon", "MultiPolygon"});
  if (type == "Polygon") {
    location.area.push_back(read_polygon(ctx, geometry["coordinates"], "geometry.coordinates"));
  } else {
    location.area = read_multipolygon(ctx, geometry["coordinates"], "geometry.coordinates");
  }
  return location;
}

TargetPrior read_target(const Context& ctx, const json& geometry, const Properties& props) {
  TargetPrior prior;
  prior.target = props.required_symbol("target");
  if (prior.target == "any") ctx.fail("properties.target: 'any' is reserved (it means the uniform distribution)");
  prior.weight = props.positive("weight").value_or(1.0);
  const std::string type = geometry_type(ctx, geometry, "target", {"Point", "Polygon"});
  if (type == "Point") {
    prior.point = read_position(ctx, geometry["coordinates"], "geometry.coordinates");
    prior.sigma_m = props.positive("sigma_m").value_or(prior.sigma_m);
  } else {
    props.forbid("sigma_m", "applies to Point targets only (a Polygon target is uniform)");
    prior.polygon = read_polygon(ctx, geometry["coordinates"], "geometry.coordinates");
  }
  return prior;
}

Structure read_structure(const Context& ctx, const json& geometry, const Properties& props, std::string id) {
  Structure s;
  s.id = std::move(id);
  const std::string kind = props.required_symbol("structure");
  if (kind == "wall")
    s.kind = StructureKind::Wall;
  else if (kind == "window")
    s.kind = StructureKind::Window;
  else if (kind == "door")
    s.kind = StructureKind::Door;
  else if (kind == "furniture")
    s.kind = StructureKind::Furniture;
  else
    ctx.fail("properties.structure: unknown structure " + in_quotes(kind) + " (wall, window, door or furniture)");
  s.height_m = props.positive("height_m");
  if (const auto state = props.string("state")) {
    if (s.kind != StructureKind::Door) ctx.fail("properties.state: only doors have a state");
    if (*state == "open")
      s.open = true;
    else if (*state == "closed")
      s.open = false;
    else
      ctx.fail("properties.state: must be 'open' or 'closed', got " + in_quotes(*state));
  }
  if (const auto cls = props.string("class")) {
    if (s.kind != StructureKind::Furniture) ctx.fail("properties.class: only furniture has a class");
    s.object_class = *cls;
  }
  const std::string type = geometry_type(ctx, geometry, "structure", {"LineString", "Polygon"});
  if (type == "LineString")
    s.line = read_linestring(ctx, geometry["coordinates"], "geometry.coordinates");
  else
    s.polygon = read_polygon(ctx, geometry["coordinates"], "geometry.coordinates");
  return s;
}

/// The feature's symbol: `properties.id`, else the feature's own GeoJSON `id` (string or number).
std::string feature_id(const Context& ctx, const json& feature, const json& properties) {
  if (properties.contains("id") && !properties["id"].is_null()) {
    if (!properties["id"].is_string()) ctx.fail("properties.id: must be a string, got " + shown(properties["id"]));
    return properties["id"].get<std::string>();
  }
  if (feature.contains("id")) {
    const json& id = feature["id"];
    if (id.is_string()) return id.get<std::string>();
    if (id.is_number_integer()) return id.dump();
    if (!id.is_null()) ctx.fail("id: a feature id must be a string or an integer, got " + shown(id));
  }
  return {};
}

SemanticMap parse_document(const json& doc, const std::string& source, const Progress& progress) {
  const Context top{source, "document"};
  if (!doc.is_object()) top.fail("expected a GeoJSON FeatureCollection object");
  const auto type = doc.find("type");
  if (type == doc.end() || *type != "FeatureCollection") {
    Context{source, "type"}.fail("must be \"FeatureCollection\"");
  }
  const auto frame = doc.find("frame");
  if (frame == doc.end()) {
    Context{source, "frame"}.fail(
        "missing: add \"frame\": \"map\" (coordinates are map-frame metres; unlabelled GeoJSON means WGS84 degrees)");
  }
  if (*frame != "map") Context{source, "frame"}.fail("must be \"map\" (map-frame metres), got " + shown(*frame));
  const auto features = doc.find("features");
  if (features == doc.end() || !features->is_array()) Context{source, "features"}.fail("missing or not an array");

  SemanticMap map;
  std::map<std::string, std::size_t> location_index;  // id -> feature index, for duplicates
  for (std::size_t i = 0; i < features->size(); ++i) {
    if ((i & 255U) == 0) progress.throw_if_cancelled();
    const json& feature = (*features)[i];
    Context ctx{source, "features[" + std::to_string(i) + "]"};
    if (!feature.is_object()) ctx.fail("must be a GeoJSON Feature object");
    const auto ftype = feature.find("type");
    if (ftype == feature.end() || *ftype != "Feature") ctx.fail("type: must be \"Feature\"");
    const auto props_it = feature.find("properties");
    if (props_it == feature.end() || !props_it->is_object()) ctx.fail("properties: missing or not an object");
    const json& properties = *props_it;
    std::string id = feature_id(ctx, feature, properties);
    if (!id.empty()) ctx.where += " (id " + in_quotes(id) + ")";
    const Properties props(ctx, properties);
    const auto kind = props.string("kind");
    if (!kind) ctx.fail("properties.kind: missing (location, target or structure)");
    const auto geometry_it = feature.find("geometry");
    if (geometry_it == feature.end() || geometry_it->is_null()) ctx.fail("geometry: missing");
    const json& geometry = *geometry_it;
    if (*kind == "location") {
      Location location = read_location(ctx, geometry, props, std::move(id));
      if (const auto [it, inserted] = location_index.emplace(location.id, i); !inserted) {
        ctx.fail("properties.id: duplicate location id " + in_quotes(location.id) + " (first at features[" +
                 std::to_string(it->second) + "])");
      }
      map.locations.push_back(std::move(location));
    } else if (*kind == "target") {
      map.targets.push_back(read_target(ctx, geometry, props));
    } else if (*kind == "structure") {
      map.structures.push_back(read_structure(ctx, geometry, props, std::move(id)));
    } else {
      ctx.fail("properties.kind: unknown kind " + in_quotes(*kind) + " (location, target or structure)");
    }
  }
  return map;
}

// ---- writing -----------------------------------------------------------------------------------

json position_json(const Eigen::Vector2d& p) {
  return json::array({p.x(), p.y()});
}

json ring_json(const Ring& ring) {
  json out = json::array();
  for (const Eigen::Vector2d& p : ring) out.push_back(position_json(p));
  if (!ring.empty()) out.push_back(position_json(ring.front()));  // GeoJSON rings are closed
  return out;
}

json polygon_json(const Polygon& polygon) {
  json out = json::array({ring_json(polygon.outer)});
  for (const Ring& hole : polygon.holes) out.push_back(ring_json(hole));
  return out;
}

json feature_json(json geometry, json properties) {
  return json{{"type", "Feature"}, {"properties", std::move(properties)}, {"geometry", std::move(geometry)}};
}

json location_json(const Location& l) {
  json geometry;
  if (l.area.size() == 1) {
    geometry = {{"type", "Polygon"}, {"coordinates", polygon_json(l.area.front())}};
  } else {
    json polygons = json::array();
    for (const Polygon& p : l.area) polygons.push_back(polygon_json(p));
    geometry = {{"type", "MultiPolygon"}, {"coordinates", std::move(polygons)}};
  }
  return feature_json(
      std::move(geometry),
      {{"kind", "location"}, {"id", l.id}, {"names", l.names}, {"category", l.category}, {"accessible", l.accessible}});
}

json target_json(const TargetPrior& t) {
  json properties{{"kind", "target"}, {"target", t.target}, {"weight", t.weight}};
  json geometry;
  if (t.point) {
    properties["sigma_m"] = t.sigma_m;
    geometry = {{"type", "Point"}, {"coordinates", position_json(*t.point)}};
  } else if (t.polygon) {
    geometry = {{"type", "Polygon"}, {"coordinates", polygon_json(*t.polygon)}};
  }
  return feature_json(std::move(geometry), std::move(properties));
}

json structure_json(const Structure& s) {
  json properties{{"kind", "structure"}, {"structure", structure_kind_name(s.kind)}};
  if (!s.id.empty()) properties["id"] = s.id;
  if (s.height_m) properties["height_m"] = *s.height_m;
  if (s.kind == StructureKind::Door) properties["state"] = s.open ? "open" : "closed";
  if (!s.object_class.empty()) properties["class"] = s.object_class;
  json geometry;
  if (s.line) {
    json line = json::array();
    for (const Eigen::Vector2d& p : *s.line) line.push_back(position_json(p));
    geometry = {{"type", "LineString"}, {"coordinates", std::move(line)}};
  } else if (s.polygon) {
    geometry = {{"type", "Polygon"}, {"coordinates", polygon_json(*s.polygon)}};
  }
  return feature_json(std::move(geometry), std::move(properties));
}

}  // namespace

std::string_view structure_kind_name(StructureKind kind) noexcept {
  switch (kind) {
    case StructureKind::Wall:
      return "wall";
    case StructureKind::Window:
      return "window";
    case StructureKind::Door:
      return "door";
    case StructureKind::Furniture:
      return "furniture";
  }
  return "wall";
}

const Location* SemanticMap::find_location(std::string_view id) const noexcept {
  const auto it = std::find_if(locations.begin(), locations.end(), [&](const Location& l) { return l.id == id; });
  return it == locations.end() ? nullptr : &*it;
}

bool SemanticMap::accessible_at(const Eigen::Vector2d& p) const {
  return std::none_of(locations.begin(), locations.end(),
                      [&](const Location& l) { return !l.accessible && contains(l.area, p); });
}

std::vector<std::string> SemanticMap::target_symbols() const {
  std::vector<std::string> symbols;
  for (const TargetPrior& t : targets) symbols.push_back(t.target);
  std::sort(symbols.begin(), symbols.end());
  symbols.erase(std::unique(symbols.begin(), symbols.end()), symbols.end());
  return symbols;
}

SemanticMap parse_semantic_map(std::string_view geojson, const std::string& source, const Progress& progress) {
  json doc;
  try {
    doc = qaview::detail::parse_json(geojson, source, {}, progress);
  } catch (const json::exception& e) {
    throw FormatError(source, "document", std::string("invalid JSON: ") + e.what());
  }
  try {
    return parse_document(doc, source, progress);
  } catch (const json::exception& e) {  // every access is type-checked; this is a safety net
    throw FormatError(source, "document", std::string("unexpected JSON structure: ") + e.what());
  }
}

SemanticMap load_semantic_map(const std::filesystem::path& path) {
  return parse_semantic_map(qaview::detail::read_text_file(path), path.string());
}

std::string format_semantic_map(const SemanticMap& map, const Progress& progress) {
  std::string text = "{\"type\": \"FeatureCollection\", \"frame\": \"map\", \"features\": [";
  std::size_t n = 0;
  const auto add = [&](const json& feature) {
    if ((n & 255U) == 0) progress.throw_if_cancelled();
    text += (n++ == 0 ? "\n" : ",\n");
    text += feature.dump();
  };
  for (const Location& l : map.locations) add(location_json(l));
  for (const TargetPrior& t : map.targets) add(target_json(t));
  for (const Structure& s : map.structures) add(structure_json(s));
  text += "\n]}\n";
  try {
    (void)parse_semantic_map(text, "<semantic map being saved>", progress);
  } catch (const FormatError& e) {
    throw InvalidArgument("map", std::string("not a valid semantic map: ") + e.what());
  }
  return text;
}

void save_semantic_map(const SemanticMap& map, const std::filesystem::path& path) {
  write_text_atomically(path, format_semantic_map(map));
}

void check_inside(const SemanticMap& map, const MapGeometry& grid, const std::string& source) {
  // The map's extent is a box of the grid's axis-aligned frame: a rotated map's annotations are
  // turned into that frame (MapGeometry::to_aligned) before they are compared with it.
  BoundingBox extent;
  extent.extend(grid.origin);
  extent.extend(grid.origin + grid.resolution * Eigen::Vector2d(grid.width, grid.height));
  const auto outside = [&](const std::string& where) {
    throw FormatError(
        source, where,
        "lies entirely outside the map [" + format_number(extent.min.x()) + ", " + format_number(extent.max.x()) +
            "] x [" + format_number(extent.min.y()) + ", " + format_number(extent.max.y()) + "] m" +
            (grid.rotated() ? " (rotated by the map's yaw " + format_number(grid.yaw) + " rad about its origin)"
                            : std::string()));
  };
  const auto inside_polygon = [&](const Polygon& p) {
    return intersects(grid.rotated() ? grid.to_aligned(p) : p, extent);
  };
  const auto inside_line = [&](const LineString& line, const BoundingBox& box) {
    return intersects(grid.rotated() ? grid.to_aligned(line) : line, box);
  };
  for (std::size_t i = 0; i < map.locations.size(); ++i) {
    const Location& l = map.locations[i];
    if (std::none_of(l.area.begin(), l.area.end(), inside_polygon)) {
      outside("locations[" + std::to_string(i) + "] (id " + in_quotes(l.id) + ")");
    }
  }
  for (std::size_t i = 0; i < map.targets.size(); ++i) {
    const TargetPrior& t = map.targets[i];
    bool inside = false;
    if (t.point) {
      BoundingBox grown = extent;
      grown.min.array() -= 4.0 * t.sigma_m;
      grown.max.array() += 4.0 * t.sigma_m;
      inside = inside_line(LineString{*t.point}, grown);
    } else if (t.polygon) {
      inside = inside_polygon(*t.polygon);
    }
    if (!inside) outside("targets[" + std::to_string(i) + "] (target " + in_quotes(t.target) + ")");
  }
  for (std::size_t i = 0; i < map.structures.size(); ++i) {
    const Structure& s = map.structures[i];
    const bool inside = (s.line && inside_line(*s.line, extent)) || (s.polygon && inside_polygon(*s.polygon));
    if (!inside)
      outside("structures[" + std::to_string(i) + "]" + (s.id.empty() ? "" : " (id " + in_quotes(s.id) + ")"));
  }
}

namespace {

double region_coordinate(const Context& ctx, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v)) ctx.fail(key + ": not a number");
  if (!std::isfinite(v)) ctx.fail(key + ": not finite");
  if (std::abs(v) > kMaxCoordinateM) ctx.fail(key + ": exceeds " + format_number(kMaxCoordinateM) + " m in magnitude");
  return v;
}

}  // namespace

Location load_region_yaml(const std::filesystem::path& path, std::string id) {
  const std::string source = path.string();
  const YAML::Node doc = qaview::detail::load_yaml_file(path);
  try {
    if (!doc.IsMap()) Context{source, "document"}.fail("expected a mapping with key 'coordinates'");
    for (const auto& [key, value] : qaview::detail::YamlFields(source).entries(doc, "document"))  // repeated: error
      if (key != "coordinates" && key != "type")
        Context{source, "key '" + key + "'"}.fail("unknown key (coordinates, type)");
    if (const YAML::Node type = doc["type"]; type && !type.IsScalar())
      Context{source, "key 'type'"}.fail("must be a string");
    const YAML::Node coordinates = doc["coordinates"];
    const Context ctx{source, "key 'coordinates'"};
    if (!coordinates) ctx.fail("missing");
    if (!coordinates.IsSequence()) ctx.fail("must be a list of [x, y] pairs");
    Ring ring;
    for (std::size_t i = 0; i < coordinates.size(); ++i) {
      const Context at{source, "coordinates[" + std::to_string(i) + "]"};
      const YAML::Node xy = coordinates[i];
      if (!xy.IsSequence() || xy.size() != 2) at.fail("must be a pair [x, y]");
      const Eigen::Vector2d p(region_coordinate(at, xy[0], "x"), region_coordinate(at, xy[1], "y"));
      if (ring.empty() || ring.back() != p) ring.push_back(p);
    }
    if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();  // closing vertex repeated
    Location location;
    location.id = id.empty() ? path.stem().string() : std::move(id);
    Polygon polygon{std::move(ring), {}};
    if (const std::string why = detail::polygon_problem(polygon); !why.empty()) ctx.fail(why);
    normalize_orientation(polygon);
    location.area.push_back(std::move(polygon));
    return location;
  } catch (const YAML::Exception& e) {
    throw FormatError(source, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
}

Location load_region(const std::filesystem::path& path, const std::string& id) {
  const auto ext = path.extension().string();
  if (ext != ".geojson" && ext != ".json") return load_region_yaml(path, id);
  const SemanticMap semantics = load_semantic_map(path);
  if (!id.empty()) {
    if (const Location* l = semantics.find_location(id)) return *l;
    throw InvalidArgument("location", "no location '" + id + "' in " + path.string());
  }
  if (semantics.locations.size() != 1)
    throw InvalidArgument(
        "location", path.string() + " has " + std::to_string(semantics.locations.size()) + " locations: name one");
  return semantics.locations.front();
}

}  // namespace qaview::world

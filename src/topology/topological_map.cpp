// Loading and saving the topological map in the original system's YAML format
// (`id`, `places: [{id, metric_map_id, views: [{id, x, y, theta}]}]`), plus qaview's optional
// `edges: [{a, b, length}]` list.

#include "qaview/topology/topological_map.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/detail/text_input.hpp"
#include "core/detail/yaml_fields.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"

namespace qaview::topology {

std::optional<std::string> edge_problem(const Edge& e) {
  if (e.a == e.b) return "joins place " + std::to_string(e.a) + " to itself";
  if (!(e.length_m >= 0)) return "length must be >= 0 m (got " + std::to_string(e.length_m) + ")";
  return std::nullopt;
}

std::vector<Viewpoint> TopologicalMap::viewpoints() const {
  std::vector<Viewpoint> all;
  for (const Place& p : places) all.insert(all.end(), p.views.begin(), p.views.end());
  return all;
}

namespace {

/// The place's fields with the shared wording (qaview::detail::YamlFields).
struct Reader {
  detail::YamlFields fields;

  static std::string at(const char* key, const std::string& where) {
    return where.empty() ? detail::key_where(key) : where + "." + key;
  }
  YAML::Node child(const YAML::Node& parent, const char* key, const std::string& where) const {
    return fields.required(parent, key, at(key, where));
  }
  int id(const YAML::Node& parent, const char* key, const std::string& where) const {
    return static_cast<int>(fields.integer(child(parent, key, where), at(key, where), std::numeric_limits<int>::min(),
                                           std::numeric_limits<int>::max()));
  }
  std::string text(const YAML::Node& parent, const char* key, const std::string& where) const {
    return fields.text(child(parent, key, where), at(key, where));
  }
  double finite(const YAML::Node& parent, const char* key, const std::string& where) const {
    return fields.number(child(parent, key, where), at(key, where));
  }
};

TopologicalMap parse(const YAML::Node& root, const std::string& file) {
  const Reader r{detail::YamlFields(file)};
  if (!root.IsMap()) throw FormatError(file, "document", "must be a mapping with 'id' and 'places'");
  TopologicalMap map;
  if (root["id"]) map.id = r.text(root, "id", "");
  const YAML::Node places = root["places"];
  if (!places) throw FormatError(file, "key 'places'", "missing");
  if (!places.IsSequence() && !places.IsNull()) throw FormatError(file, "key 'places'", "must be a list");
  std::set<int> place_ids, view_ids;
  for (std::size_t i = 0; places.IsSequence() && i < places.size(); ++i) {
    const std::string where = "places[" + std::to_string(i) + "]";
    const YAML::Node pn = places[i];
    if (!pn.IsMap()) throw FormatError(file, where, "must be a mapping");
    Place place;
    place.id = r.id(pn, "id", where);
    if (!place_ids.insert(place.id).second)
      throw FormatError(file, where + ".id", "duplicate place id " + std::to_string(place.id));
    if (pn["metric_map_id"]) {
      const auto mm = r.text(pn, "metric_map_id", where);
      if (map.metric_map_id.empty()) map.metric_map_id = mm;
    }
    const bool has_xy = pn["x"] || pn["y"];
    if (has_xy) place.position = {r.finite(pn, "x", where), r.finite(pn, "y", where)};
    const YAML::Node views = pn["views"];
    if (views && !views.IsSequence() && !views.IsNull()) throw FormatError(file, where + ".views", "must be a list");
    for (std::size_t j = 0; views && views.IsSequence() && j < views.size(); ++j) {
      const std::string vw = where + ".views[" + std::to_string(j) + "]";
      const YAML::Node vn = views[j];
      if (!vn.IsMap()) throw FormatError(file, vw, "must be a mapping");
      Viewpoint v;
      v.id = r.id(vn, "id", vw);
      if (!view_ids.insert(v.id).second)
        throw FormatError(file, vw + ".id", "duplicate view id " + std::to_string(v.id));
      v.place_id = place.id;
      v.x = r.finite(vn, "x", vw);
      v.y = r.finite(vn, "y", vw);
      v.theta = r.finite(vn, "theta", vw);
      place.views.push_back(v);
    }
    if (!has_xy) {
      if (place.views.empty()) throw FormatError(file, where, "has neither views nor x/y: its position is unknown");
      place.position = {place.views.front().x, place.views.front().y};
    }
    map.places.push_back(std::move(place));
  }
  const YAML::Node edges = root["edges"];
  if (edges && !edges.IsSequence() && !edges.IsNull()) throw FormatError(file, "key 'edges'", "must be a list");
  for (std::size_t i = 0; edges && edges.IsSequence() && i < edges.size(); ++i) {
    const std::string where = "edges[" + std::to_string(i) + "]";
    if (!edges[i].IsMap()) throw FormatError(file, where, "must be a mapping");
    Edge e;
    e.a = r.id(edges[i], "a", where);
    e.b = r.id(edges[i], "b", where);
    for (const int id : {e.a, e.b})
      if (!place_ids.count(id)) throw FormatError(file, where, "refers to unknown place id " + std::to_string(id));
    if (e.a == e.b) throw FormatError(file, where, *edge_problem(e));
    if (edges[i]["length"]) {
      e.length_m = r.finite(edges[i], "length", where);
      if (const auto why = edge_problem(e)) throw FormatError(file, where + ".length", *why);
    } else {
      const Place* pa = nullptr;
      const Place* pb = nullptr;
      for (const Place& p : map.places) {
        if (p.id == e.a) pa = &p;
        if (p.id == e.b) pb = &p;
      }
      e.length_m = (pa->position - pb->position).norm();
    }
    map.edges.push_back(e);
  }
  if (map.metric_map_id.empty()) map.metric_map_id = map.id;
  return map;
}

/// Shortest decimal text that reads back to the same double.
std::string number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// A YAML plain scalar, quoted when it could be mis-read.
std::string text(const std::string& s) {
  YAML::Emitter e;
  e << s;
  return e.c_str();
}

}  // namespace

TopologicalMap load_topological_map(const std::filesystem::path& path) {
  const std::string file = path.string();
  const YAML::Node root = qaview::detail::load_yaml_file(path);
  return parse(root, file);
}

void save_topological_map(const TopologicalMap& map, const std::filesystem::path& path) {
  std::string out;
  const std::string metric = text(map.metric_map_id.empty() ? map.id : map.metric_map_id);
  out += "id: " + text(map.id) + "\nplaces:\n";
  for (const Place& p : map.places) {
    out += "  - id: " + std::to_string(p.id) + "\n    metric_map_id: " + metric + "\n";
    out += "    x: " + number(p.position.x()) + "\n    y: " + number(p.position.y()) + "\n";
    out += p.views.empty() ? "    views: []\n" : "    views:\n";
    for (const Viewpoint& v : p.views) {
      out += "      - id: " + std::to_string(v.id) + "\n        x: " + number(v.x) + "\n        y: " + number(v.y) +
             "\n        theta: " + number(v.theta) + "\n";
    }
  }
  if (!map.edges.empty()) {
    out += "edges:\n";
    for (const Edge& e : map.edges)
      out +=
          "  - {a: " + std::to_string(e.a) + ", b: " + std::to_string(e.b) + ", length: " + number(e.length_m) + "}\n";
  }
  write_text_atomically(path, out);
}

}  // namespace qaview::topology

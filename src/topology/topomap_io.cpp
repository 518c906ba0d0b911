// JSON and nav2 route-graph GeoJSON forms of the topological map (see topomap_io.hpp).

#include "qaview/topology/topomap_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "core/detail/text_input.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"

namespace qaview::topology {

using nlohmann::json;

std::string to_json(const TopologicalMap& map) {
  json places = json::array();
  for (const Place& p : map.places) {
    json views = json::array();
    for (const Viewpoint& v : p.views) views.push_back({{"id", v.id}, {"x", v.x}, {"y", v.y}, {"theta", v.theta}});
    places.push_back({{"id", p.id}, {"x", p.position.x()}, {"y", p.position.y()}, {"views", std::move(views)}});
  }
  json edges = json::array();
  for (const Edge& e : map.edges) edges.push_back({{"a", e.a}, {"b", e.b}, {"length", e.length_m}});
  const json doc = {{"id", map.id},
                    {"metric_map_id", map.metric_map_id},
                    {"frame", "map"},
                    {"places", std::move(places)},
                    {"edges", std::move(edges)}};
  return doc.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

TopologicalMap from_json(const std::string& text, const std::string& file) {
  const json doc = qaview::detail::parse_json(text, file);
  const auto number = [&](const json& o, const char* key, const std::string& where) {
    if (!o.is_object() || !o.contains(key) || !o[key].is_number())
      throw FormatError(file, where + "." + key, "missing or not a number");
    const double v = o[key].get<double>();
    if (!std::isfinite(v)) throw FormatError(file, where + "." + key, "must be finite");
    return v;
  };
  const auto integer = [&](const json& o, const char* key, const std::string& where) {
    if (!o.is_object() || !o.contains(key) || !o[key].is_number_integer())
      throw FormatError(file, where + "." + key, "missing or not an integer");
    const json& v = o[key];
    const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<int>::max())
                                             : v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                                   v.get<std::int64_t>() <= std::numeric_limits<int>::max();
    if (!fits)
      throw FormatError(file, where + "." + key,
                        "must be in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
                            std::to_string(std::numeric_limits<int>::max()) + "] (got " + v.dump() + ")");
    return static_cast<int>(v.get<std::int64_t>());
  };
  if (!doc.is_object() || !doc.contains("places") || !doc["places"].is_array())
    throw FormatError(file, "places", "missing or not an array");
  if (!doc.contains("frame") || !doc["frame"].is_string() || doc["frame"].get<std::string>() != "map")
    throw FormatError(file, "frame",
                      "must be \"map\" (got " + (doc.contains("frame") ? doc["frame"].dump() : "nothing") + ")");
  TopologicalMap m;
  std::set<int> place_ids, view_ids;
  if (doc.contains("id") && doc["id"].is_string()) m.id = doc["id"].get<std::string>();
  m.metric_map_id = doc.contains("metric_map_id") && doc["metric_map_id"].is_string()
                        ? doc["metric_map_id"].get<std::string>()
                        : m.id;
  for (std::size_t i = 0; i < doc["places"].size(); ++i) {
    const json& pj = doc["places"][i];
    const std::string where = "places[" + std::to_string(i) + "]";
    Place p;
    p.id = integer(pj, "id", where);
    if (!place_ids.insert(p.id).second)
      throw FormatError(file, where + ".id", "duplicate place id " + std::to_string(p.id));
    p.position = {number(pj, "x", where), number(pj, "y", where)};
    if (pj.contains("views")) {
      if (!pj["views"].is_array()) throw FormatError(file, where + ".views", "not an array");
      for (std::size_t k = 0; k < pj["views"].size(); ++k) {
        const std::string vw = where + ".views[" + std::to_string(k) + "]";
        const json& vj = pj["views"][k];
        p.views.push_back(
            {integer(vj, "id", vw), p.id, number(vj, "x", vw), number(vj, "y", vw), number(vj, "theta", vw)});
        if (!view_ids.insert(p.views.back().id).second)
          throw FormatError(file, vw + ".id", "duplicate view id " + std::to_string(p.views.back().id));
      }
    }
    m.places.push_back(std::move(p));
  }
  if (doc.contains("edges")) {
    if (!doc["edges"].is_array()) throw FormatError(file, "edges", "not an array");
    for (std::size_t i = 0; i < doc["edges"].size(); ++i) {
      const std::string where = "edges[" + std::to_string(i) + "]";
      const json& ej = doc["edges"][i];
      Edge e{integer(ej, "a", where), integer(ej, "b", where), number(ej, "length", where)};
      for (const int id : {e.a, e.b})
        if (!place_ids.count(id)) throw FormatError(file, where, "refers to unknown place id " + std::to_string(id));
      if (const auto why = edge_problem(e)) throw FormatError(file, where, *why);
      m.edges.push_back(e);
    }
  }
  return m;
}

std::string to_route_geojson(const TopologicalMap& map) {
  json features = json::array();
  int max_id = 0;
  for (const Place& p : map.places) {
    max_id = std::max(max_id, p.id);
    features.push_back({{"type", "Feature"},
                        {"properties", {{"id", p.id}, {"frame", "map"}, {"metadata", {{"place_id", p.id}}}}},
                        {"geometry", {{"type", "Point"}, {"coordinates", {p.position.x(), p.position.y()}}}}});
  }
  const auto position = [&](int id) {
    const auto it = std::find_if(map.places.begin(), map.places.end(), [&](const Place& p) { return p.id == id; });
    if (it == map.places.end())
      throw InvalidArgument("map.edges", "edge refers to unknown place id " + std::to_string(id));
    return it->position;
  };
  int edge_id = max_id;
  for (const Edge& e : map.edges) {
    const Eigen::Vector2d a = position(e.a), b = position(e.b);
    for (const auto& [from, to, pf, pt] : {std::tuple{e.a, e.b, a, b}, std::tuple{e.b, e.a, b, a}}) {
      features.push_back(
          {{"type", "Feature"},
           {"properties",
            {{"id", ++edge_id},
             {"startid", from},
             {"endid", to},
             {"cost", e.length_m},
             {"overridable", true},
             {"metadata", {{"length_m", e.length_m}}}}},
           {"geometry", {{"type", "MultiLineString"}, {"coordinates", {{{pf.x(), pf.y()}, {pt.x(), pt.y()}}}}}}});
    }
  }
  const json doc = {
      {"type", "FeatureCollection"}, {"name", map.id}, {"frame", "map"}, {"features", std::move(features)}};
  return doc.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

TopologicalMap read_topological_map(const std::filesystem::path& path) {
  if (path.extension() == ".json") return from_json(qaview::detail::read_text_file(path), path.string());
  return load_topological_map(path);
}

void save_topological_map_json(const TopologicalMap& map, const std::filesystem::path& path) {
  write_text_atomically(path, to_json(map));
}

void save_route_geojson(const TopologicalMap& map, const std::filesystem::path& path) {
  write_text_atomically(path, to_route_geojson(map));
}

}  // namespace qaview::topology

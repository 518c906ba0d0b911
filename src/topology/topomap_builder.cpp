// From an occupancy map to a topological map (see topomap_builder.hpp).

#include "qaview/topology/topomap_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/core/strings.hpp"

namespace qaview::topology {

Validation TopomapOptions::validate() const {
  if (auto why = nested("gibbs", gibbs.validate())) return why;
  if (views_per_place <= 0 || views_per_place > 360)
    return invalid("views_per_place", "must be in [1, 360] (got " + std::to_string(views_per_place) + ")");
  if (!(max_edge_length_m >= 0.01 && max_edge_length_m <= 1000))
    return invalid("max_edge_length_m", "must be in [0.01, 1000] m (got " + std::to_string(max_edge_length_m) + ")");
  if (!is_utf8(id)) return invalid("id", "must be UTF-8 text (it is written to YAML and JSON)");
  return std::nullopt;
}

namespace {

/// Yaw of view k of n in the map frame: k · 2π / n in the grid's frame, so that the views of a
/// rotated map turn with it; in [0, 2π).
double view_yaw(const world::MapGeometry& g, int k, int n) {
  const double a = 2.0 * M_PI * k / n;
  if (!g.rotated()) return a;
  const double t = std::fmod(g.from_grid_angle(a), 2.0 * M_PI);
  return t < 0 ? t + 2.0 * M_PI : t;
}

}  // namespace

TopologicalMap make_places(const world::MapGeometry& g, const std::vector<std::size_t>& cells, int views_per_place,
                           const std::string& id) {
  if (views_per_place <= 0 || views_per_place > 360) throw InvalidArgument("views_per_place", "must be in [1, 360]");
  TopologicalMap m;
  m.id = id;
  m.metric_map_id = id;
  int view_id = 1;
  for (const std::size_t c : cells) {
    Place p;
    p.id = static_cast<int>(m.places.size()) + 1;
    p.position = g.cell_center(static_cast<int>(c % std::size_t(g.width)), static_cast<int>(c / std::size_t(g.width)));
    for (int k = 0; k < views_per_place; ++k)
      p.views.push_back({view_id++, p.id, p.position.x(), p.position.y(), view_yaw(g, k, views_per_place)});
    m.places.push_back(std::move(p));
  }
  return m;
}

bool line_of_sight(const world::OccupancyMap& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  // Amanatides–Woo traversal of every cell the segment touches.
  const world::MapGeometry& g = map.geometry();
  const Eigen::Vector2d pa = g.to_grid(a), pb = g.to_grid(b);
  const auto inside = [&](const Eigen::Vector2d& q) {  // outside cells are unknown: no sight (and no int overflow)
    return q.allFinite() && q.x() >= 0 && q.y() >= 0 && q.x() < g.width && q.y() < g.height;
  };
  if (!inside(pa) || !inside(pb)) return false;
  int x = static_cast<int>(std::floor(pa.x())), y = static_cast<int>(std::floor(pa.y()));
  const int ex = static_cast<int>(std::floor(pb.x())), ey = static_cast<int>(std::floor(pb.y()));
  const Eigen::Vector2d d = pb - pa;
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dtx = d.x() != 0 ? std::abs(1.0 / d.x()) : inf, dty = d.y() != 0 ? std::abs(1.0 / d.y()) : inf;
  double tx = d.x() != 0 ? ((sx > 0 ? std::floor(pa.x()) + 1 - pa.x() : pa.x() - std::floor(pa.x())) * dtx) : inf;
  double ty = d.y() != 0 ? ((sy > 0 ? std::floor(pa.y()) + 1 - pa.y() : pa.y() - std::floor(pa.y())) * dty) : inf;
  const int steps = std::abs(ex - x) + std::abs(ey - y);
  for (int i = 0;; ++i) {
    if (map.state(x, y) != world::CellState::Free) return false;
    if (i >= steps) break;
    if (tx < ty) {
      x += sx;
      tx += dtx;
    } else {
      y += sy;
      ty += dty;
    }
  }
  return true;
}

std::vector<Edge> connect_places(const std::vector<Place>& places, const world::OccupancyMap& map, double max_length_m,
                                 const Progress& progress) {
  if (!(max_length_m >= 0.01 && max_length_m <= 1000))
    throw InvalidArgument("max_length_m", "must be in [0.01, 1000] m");
  for (const Place& p : places)
    if (!(std::abs(p.position.x()) <= world::kMaxCoordinate && std::abs(p.position.y()) <= world::kMaxCoordinate))
      throw InvalidArgument("places", "place " + std::to_string(p.id) + " lies outside [-1e6, 1e6] m");
  // Buckets of side max_length_m: candidates are in the 3 × 3 buckets around a place.
  const auto key = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(static_cast<int>(std::floor(p.x() / max_length_m)),
                           static_cast<int>(std::floor(p.y() / max_length_m)));
  };
  const auto hash = [](const Eigen::Vector2i& k) { return (std::int64_t(k.x()) << 32) ^ std::uint32_t(k.y()); };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> buckets;
  for (std::size_t i = 0; i < places.size(); ++i) buckets[hash(key(places[i].position))].push_back(i);
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < places.size(); ++i) {
    if (i % 256 == 0) progress.throw_if_cancelled();
    const Eigen::Vector2i k = key(places[i].position);
    std::vector<std::size_t> near;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (const auto it = buckets.find(hash(k + Eigen::Vector2i(dx, dy))); it != buckets.end())
          for (const std::size_t j : it->second)
            if (j > i) near.push_back(j);
    std::sort(near.begin(), near.end());
    for (const std::size_t j : near) {
      const double len = (places[i].position - places[j].position).norm();
      if (len <= max_length_m && line_of_sight(map, places[i].position, places[j].position))
        edges.push_back({places[i].id, places[j].id, len});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.a != b.a ? a.a < b.a : a.b < b.b; });
  return edges;
}

TopomapResult build_topological_map(const world::OccupancyMap& map, const TopomapOptions& options,
                                    const Progress& progress) {
  throw_if_invalid(options.validate(), "TopomapOptions");
  TopomapResult r;
  progress("distance fields", 0.0);
  Stopwatch lap;
  r.fields = compute_distance_fields(map, options.gibbs.skeleton, progress);
  r.timings.fields_s = lap.restart();
  progress.throw_if_cancelled();
  r.potentials = compute_potentials(r.fields, options.gibbs.potentials);
  progress.throw_if_cancelled();
  r.region = candidate_region(r.fields, r.potentials, options.gibbs);
  progress.throw_if_cancelled();
  r.timings.potentials_s = lap.restart();
  progress("distance fields", 1.0);
  r.sample = sample_places(r.potentials, r.region, options.gibbs, progress);
  r.timings.sampling_s = lap.restart();
  progress("viewpoints", 0.0);
  progress.throw_if_cancelled();
  r.map = make_places(map.geometry(), r.sample.places, options.views_per_place, options.id);
  progress.throw_if_cancelled();
  r.map.edges = connect_places(r.map.places, map, options.max_edge_length_m, progress);
  r.timings.map_s = lap.seconds();
  progress("viewpoints", 1.0);
  return r;
}

}  // namespace qaview::topology

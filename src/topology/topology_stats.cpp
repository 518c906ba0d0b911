// Quality statistics of a topological map (see topology_stats.hpp).

#include "qaview/topology/topology_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "qaview/core/error.hpp"
#include "qaview/topology/distance_fields.hpp"
#include "topology/detail/buffers.hpp"

namespace qaview::topology {

Validation StatsOptions::validate() const {
  const auto bad = [](double v) { return !std::isfinite(v) || v <= 0; };
  if (bad(robot_radius_m)) return invalid("robot_radius_m", "must be finite and > 0");
  if (bad(min_spacing_m)) return invalid("min_spacing_m", "must be finite and > 0");
  if (bad(coverage_radius_m)) return invalid("coverage_radius_m", "must be finite and > 0");
  return std::nullopt;
}

TopologyStats compute_stats(const TopologicalMap& topomap, const world::OccupancyMap& map, const StatsOptions& o) {
  throw_if_invalid(o.validate(), "StatsOptions");
  const world::MapGeometry& g = map.geometry();
  const std::vector<float> d_o = obstacle_distance_field(map);
  const std::vector<Place>& places = topomap.places;
  TopologyStats s;
  s.places = places.size();
  constexpr double kTolerance = 1e-6;  // metres: places exactly at a threshold do not violate it

  // Nearest neighbours (places are few: O(n²) is fine and exact).
  std::vector<double> nn(places.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < places.size(); ++i)
    for (std::size_t j = i + 1; j < places.size(); ++j) {
      const double d = (places[i].position - places[j].position).norm();
      nn[i] = std::min(nn[i], d);
      nn[j] = std::min(nn[j], d);
    }
  if (places.size() >= 2) {
    std::vector<double> sorted = nn;
    std::sort(sorted.begin(), sorted.end());
    s.min_nn_distance_m = sorted.front();
    const std::size_t m = sorted.size();
    s.median_nn_distance_m = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
  }
  for (std::size_t i = 0; i < places.size(); ++i) {
    const Eigen::Vector2i c = g.world_to_cell(places[i].position);
    const bool clear = g.contains(c.x(), c.y()) && map.state(c.x(), c.y()) == world::CellState::Free &&
                       d_o[g.index(c.x(), c.y())] >= o.robot_radius_m - kTolerance;
    const bool spaced = nn[i] >= o.min_spacing_m - kTolerance;
    s.clearance_violations += clear ? 0 : 1;
    s.spacing_violations += spaced ? 0 : 1;
    s.violating_places += (clear && spaced) ? 0 : 1;
  }
  if (!places.empty()) s.violation_fraction = double(s.violating_places) / double(places.size());

  // Coverage: mark the cells whose centre lies within the radius of a place.
  std::vector<std::uint8_t> covered = detail::make_buffer<std::uint8_t>(g.size());
  const double rad = o.coverage_radius_m;
  for (const Place& p : places) {
    const Eigen::Vector2d q = g.to_grid(p.position);
    const double rc = rad / g.resolution;
    // Clamped in double before the conversion: a place far outside the map must not overflow int.
    const auto lo = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v), 0.0, double(n))); };
    const auto hi = [](double v, int n) { return static_cast<int>(std::clamp(std::ceil(v), -1.0, double(n - 1))); };
    const int y0 = lo(q.y() - rc, g.height), y1 = hi(q.y() + rc, g.height);
    const int x0 = lo(q.x() - rc, g.width), x1 = hi(q.x() + rc, g.width);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if ((g.cell_center(x, y) - p.position).squaredNorm() <= rad * rad) covered[g.index(x, y)] = 1;
  }
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = g.index(x, y);
      if (map.state(x, y) != world::CellState::Free || !(d_o[i] > o.robot_radius_m + kTolerance)) continue;
      ++s.coverable_cells;
      s.covered_cells += covered[i];
    }
  if (s.coverable_cells) s.coverage = double(s.covered_cells) / double(s.coverable_cells);
  return s;
}

std::string format_stats(const TopologyStats& s) {
  // Distances between places need two of them; fewer is said, not shown as 0 m.
  char nn_buf[96];
  std::snprintf(nn_buf, sizeof nn_buf, "min %.3f m, median %.3f m", s.min_nn_distance_m, s.median_nn_distance_m);
  const std::string nn = s.places < 2 ? std::string("n/a (fewer than two places)") : std::string(nn_buf);
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "places: %zu\n"
      "nearest-neighbour distance: %s\n"
      "coverage: %.4f (%zu of %zu free cells farther than r from obstacles lie near a place)\n"
      "violations: %zu places (%.4f): %zu closer than r to an obstacle, %zu closer than the spacing to another place\n",
      s.places, nn.c_str(), s.coverage, s.covered_cells, s.coverable_cells, s.violating_places, s.violation_fraction,
      s.clearance_violations, s.spacing_violations);
  return buf;
}

}  // namespace qaview::topology

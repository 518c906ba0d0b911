// The next look's travel estimate (execution/detail/look.hpp): Dijkstra over M2D's cells with the
// robot's clearance, run only as far as the goals asked for need. Checked against a complete
// Dijkstra written out here, on a room split by a wall with one gap, for goals near and far,
// asked in either order, and for a goal no path reaches.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "execution/detail/look.hpp"
#include "qaview/topology/distance_fields.hpp"

using namespace qaview;

namespace {

/// 80 × 40 cells of 0.1 m; a wall at x = 3 m from y = 0 to 3.4 m (a gap from 3.4 m to 4 m), and
/// a closed box (x 5.2 .. 7.8 m, y 0.5 .. 3.5 m) that no path enters.
world::OccupancyMap room() {
  const world::MapGeometry g{80, 40, 0.1, {0.0, 0.0}, 0.0};
  std::vector<std::int8_t> v(g.size(), 0);
  for (int y = 0; y < 34; ++y) v[g.index(30, y)] = 100;
  for (int x = 52; x <= 78; ++x) v[g.index(x, 5)] = v[g.index(x, 35)] = 100;
  for (int y = 5; y <= 35; ++y) v[g.index(52, y)] = v[g.index(78, y)] = 100;
  return world::OccupancyMap(g, v);
}

/// Every cell's distance from `source` (complete Dijkstra, 8-connected).
std::vector<double> complete(const world::OccupancyMap& map, const std::vector<float>& clearance, double radius,
                             std::size_t source, double d0) {
  const auto& g = map.geometry();
  std::vector<double> d(g.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[source] = d0;
  open.emplace(d0, source);
  while (!open.empty()) {
    const auto [di, i] = open.top();
    open.pop();
    if (di > d[i]) continue;
    const int cx = static_cast<int>(i % g.width), cy = static_cast<int>(i / g.width);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !g.contains(cx + dx, cy + dy)) continue;
        const std::size_t j = g.index(cx + dx, cy + dy);
        if (clearance[j] < radius) continue;
        const double nd = di + static_cast<float>(dx != 0 && dy != 0 ? std::sqrt(2.0) * g.resolution : g.resolution);
        if (nd < d[j]) open.emplace(d[j] = nd, j);
      }
  }
  return d;
}

}  // namespace

TEST_CASE("travel distances: as far as a complete Dijkstra gives, around the wall, in any order") {
  const auto map = room();
  const auto clearance = topology::obstacle_distance_field(map);
  const double radius = 0.15;
  const Eigen::Vector2d start(1.05, 1.05);
  const auto& g = map.geometry();
  const auto d = complete(map, clearance, radius, g.index(10, 10), 0.0);
  // A goal's distance: through the cell within 1 m with the least distance plus grid offset.
  const auto expected = [&](const Eigen::Vector2d& goal) {
    const Eigen::Vector2i c = g.world_to_cell(goal);
    double best = std::numeric_limits<double>::infinity(), out = best;
    for (int dy = -10; dy <= 10; ++dy)
      for (int dx = -10; dx <= 10; ++dx) {
        if (!g.contains(c.x() + dx, c.y() + dy)) continue;
        const std::size_t i = g.index(c.x() + dx, c.y() + dy);
        if (!std::isfinite(d[i])) continue;
        const double via = d[i] + std::hypot(dx, dy) * g.resolution;
        if (via < best) best = via, out = d[i] + (goal - g.cell_center(c.x() + dx, c.y() + dy)).norm();
      }
    return out;
  };
  const std::vector<Eigen::Vector2d> goals{{1.55, 2.05}, {4.05, 1.05}, {2.55, 3.75}, {7.95, 3.85}, {0.35, 0.35}};
  execution::detail::TravelDistances forward(map, clearance, radius, start);
  for (const auto& goal : goals) CHECK(forward.to(goal) == Approx(expected(goal)).epsilon(1e-6));
  execution::detail::TravelDistances backward(map, clearance, radius, start);
  for (auto it = goals.rbegin(); it != goals.rend(); ++it)
    CHECK(backward.to(*it) == Approx(expected(*it)).epsilon(1e-6));
  // Around the wall, not through it: well above the straight line.
  CHECK(forward.to({4.05, 1.05}) > 1.5 * 3.0);
  // Inside the closed box: no path, 1.5 × the straight line.
  const Eigen::Vector2d boxed(6.5, 2.0);
  CHECK(forward.to(boxed) == Approx(1.5 * (boxed - start).norm()));
}

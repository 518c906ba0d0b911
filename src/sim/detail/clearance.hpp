#pragma once
// Private: exact clearance of a disc against square obstacle cells, and the segment test the
// planner and the robot's truth check share.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "qaview/world/occupancy_map.hpp"

namespace qaview::sim::detail {

/// Exact distance from `p` to the nearest blocked cell of a grid (cell (cx, cy) is the square
/// [origin + res·(cx, cy), origin + res·(cx + 1, cy + 1)]), looking only at cells within `limit`
/// metres; returns `limit` when none is closer. `blocked(cx, cy)` says whether a cell blocks
/// (including cells outside the grid, as the caller decides).
template <class Blocked>
double square_clearance(const Eigen::Vector2d& p, const Eigen::Vector2d& origin, double res, double limit,
                        Blocked&& blocked) {
  const Eigen::Vector2d q = (p - origin) / res;  // in cell units
  const double reach = limit / res;
  const int x0 = static_cast<int>(std::floor(q.x() - reach)), x1 = static_cast<int>(std::floor(q.x() + reach));
  const int y0 = static_cast<int>(std::floor(q.y() - reach)), y1 = static_cast<int>(std::floor(q.y() + reach));
  double best2 = reach * reach;
  for (int cy = y0; cy <= y1; ++cy) {
    const double dy = std::max({0.0, cy - q.y(), q.y() - (cy + 1)});
    if (dy * dy >= best2) continue;
    for (int cx = x0; cx <= x1; ++cx) {
      const double dx = std::max({0.0, cx - q.x(), q.x() - (cx + 1)});
      const double d2 = dx * dx + dy * dy;
      if (d2 < best2 && blocked(cx, cy)) best2 = d2;
    }
  }
  return std::sqrt(best2) * res;
}

/// square_clearance() against the cells of a 2D map's grid, `p` in map-frame metres: the point is
/// taken into the grid's axis-aligned frame (MapGeometry::to_aligned, an isometry, so distances
/// hold for a rotated grid too).
template <class Blocked>
double square_clearance(const Eigen::Vector2d& p, const world::MapGeometry& g, double limit, Blocked&& blocked) {
  return square_clearance(g.to_aligned(p), g.origin, g.resolution, limit, std::forward<Blocked>(blocked));
}

/// True when every point of segment a–b has clearance >= radius, where `clearance(p, limit)` is
/// the 1-Lipschitz distance to the nearest obstacle capped at `limit` (as square_clearance):
/// bisects until the bound (c(a) + c(b) − |ab|) / 2 >= radius proves a part, or a part shorter
/// than 1 µm has both ends clear. Points are evaluated with the cap radius + half their part's
/// length, which is all the bound can use. Gives up (false) after `budget` evaluations.
template <class Clearance>
bool segment_keeps(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius, Clearance&& clearance,
                   int budget = 4096) {
  struct Part {
    Eigen::Vector2d a, b;
    double ca, cb;
  };
  const double length = (b - a).norm();
  const double cap = radius + 0.5 * length + 1e-3;
  const double ca = clearance(a, cap), cb = clearance(b, cap);
  if (ca < radius || cb < radius) return false;
  std::vector<Part> todo{{a, b, ca, cb}};
  int evaluations = 2;
  while (!todo.empty()) {
    const Part s = todo.back();
    todo.pop_back();
    const double len = (s.b - s.a).norm();
    if ((s.ca + s.cb - len) / 2 >= radius || len < 1e-6) continue;
    if (++evaluations > budget) return false;
    const Eigen::Vector2d m = 0.5 * (s.a + s.b);
    const double cm = clearance(m, radius + 0.25 * len + 1e-3);
    if (cm < radius) return false;
    todo.push_back({s.a, m, s.ca, cm});
    todo.push_back({m, s.b, cm, s.cb});
  }
  return true;
}

/// "(x, y)" with centimetre precision, for messages.
inline std::string format_xy(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

/// A length with centimetre precision, for messages.
inline std::string format_m(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}

}  // namespace qaview::sim::detail

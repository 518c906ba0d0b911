#include "qaview/sim/grid_planner.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "qaview/core/error.hpp"
#include "qaview/topology/distance_fields.hpp"
#include "qaview/world/rasterize.hpp"
#include "sim/detail/clearance.hpp"
#include "world/detail/grid_walk.hpp"

namespace qaview::sim {
namespace {

using detail::format_m;
using detail::format_xy;

constexpr double kEps = 1e-6;
/// Longest segment path_clear() tests exactly when it does not pass over clear cells, metres.
constexpr double kExactTestMaxM = 1.5;

bool finite_non_negative(double v) {
  return std::isfinite(v) && v >= 0;
}

/// The cells a segment passes through (a supercover: both cells beside a corner it crosses
/// exactly); `visit(cx, cy)` returns false to stop early. Returns false when stopped.
template <class Visit>
bool traverse(const world::MapGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Visit&& visit) {
  const Eigen::Vector2d p = g.to_grid(a), q = g.to_grid(b);
  auto cell = [](const Eigen::Vector2d& u) {
    return Eigen::Vector2i(static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())));
  };
  return world::detail::walk_grid(p, q, cell(p), cell(q), /*supercover=*/true, visit);
}

}  // namespace

Validation GridPlannerOptions::validate() const {
  if (!(std::isfinite(robot_radius_m) && robot_radius_m > 0))
    return invalid("robot_radius_m", "must be finite and > 0 metres");
  if (!finite_non_negative(clearance_margin_m)) return invalid("clearance_margin_m", "must be finite and >= 0 metres");
  if (!finite_non_negative(inflation_band_m)) return invalid("inflation_band_m", "must be finite and >= 0 metres");
  if (!finite_non_negative(inflation_cost)) return invalid("inflation_cost", "must be finite and >= 0");
  if (!(heuristic_weight >= 0 && heuristic_weight <= 1)) return invalid("heuristic_weight", "must be in [0, 1]");
  if (!finite_non_negative(goal_tolerance_m)) return invalid("goal_tolerance_m", "must be finite and >= 0 metres");
  if (!finite_non_negative(start_escape_m)) return invalid("start_escape_m", "must be finite and >= 0 metres");
  return std::nullopt;
}

std::string to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::StartOutside:
      return "start_outside";
    case PlanStatus::StartBlocked:
      return "start_blocked";
    case PlanStatus::GoalOutside:
      return "goal_outside";
    case PlanStatus::GoalInaccessible:
      return "goal_inaccessible";
    case PlanStatus::GoalBlocked:
      return "goal_blocked";
    case PlanStatus::NoPath:
      return "no_path";
  }
  return "unknown";
}

GridPlanner::GridPlanner(const world::OccupancyMap& map, const world::SemanticMap& semantics,
                         GridPlannerOptions options)
    : options_(std::move(options)), geometry_(map.geometry()) {
  throw_if_invalid(options_.validate(), "GridPlannerOptions");
  if (geometry_.size() == 0) throw InvalidArgument("map", "has no cells");
  const std::size_t n = geometry_.size();
  lethal_m_ = options_.robot_radius_m + options_.clearance_margin_m;
  cap_m_ = lethal_m_ + options_.inflation_band_m + geometry_.resolution;
  map_obstacle_.assign(n, 0);
  for (int cy = 0; cy < geometry_.height; ++cy)
    for (int cx = 0; cx < geometry_.width; ++cx)
      map_obstacle_[geometry_.index(cx, cy)] = map.state(cx, cy) != world::CellState::Free;
  seen_.assign(n, 0);
  const auto edt = topology::squared_distance_transform(geometry_.width, geometry_.height, map_obstacle_,
                                                        /*border_is_site=*/true);
  map_distance_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    map_distance_[i] = static_cast<float>(std::min(cap_m_, std::sqrt(edt.squared_distance[i]) * geometry_.resolution));
  distance_ = map_distance_;
  map_cost_.resize(n);
  for (std::size_t i = 0; i < n; ++i) map_cost_[i] = cell_cost(map_distance_[i]);
  cost_ = map_cost_;
  forbidden_.assign(n, 0);
  for (const auto& l : semantics.locations) {
    if (l.accessible) continue;
    forbidden_ids_.push_back(l.id);
    const auto mask = world::location_mask(geometry_, l);
    for (std::size_t i = 0; i < n; ++i)
      if (mask[i]) forbidden_[i] = static_cast<std::int32_t>(forbidden_ids_.size());
  }
  g_.assign(n, 0);
  parent_.assign(n, 0);
  visit_.assign(n, 0);
  closed_.assign(n, 0);
}

bool GridPlanner::clear_cell(std::size_t i, bool map_only) const noexcept {
  return (map_only ? map_distance_[i] : distance_[i]) >= lethal_m_ - kEps;
}

bool GridPlanner::allowed(std::size_t i, int start_location) const noexcept {
  return forbidden_[i] == 0 || options_.allow_inaccessible || forbidden_[i] == start_location;
}

bool GridPlanner::traversable(int cx, int cy) const noexcept {
  if (!geometry_.contains(cx, cy)) return false;
  const std::size_t i = geometry_.index(cx, cy);
  return clear_cell(i, false) && allowed(i, 0);
}

bool GridPlanner::map_obstacle_at(const Eigen::Vector2d& p) const noexcept {
  const Eigen::Vector2i c = geometry_.world_to_cell(p);
  return !geometry_.contains(c.x(), c.y()) || map_obstacle_[geometry_.index(c.x(), c.y())] != 0;
}

std::string GridPlanner::inaccessible_location_at(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = geometry_.world_to_cell(p);
  if (!geometry_.contains(c.x(), c.y())) return {};
  const auto f = forbidden_[geometry_.index(c.x(), c.y())];
  return f == 0 ? std::string() : forbidden_ids_[static_cast<std::size_t>(f - 1)];
}

double GridPlanner::clearance(const Eigen::Vector2d& p, double limit_m) const {
  return detail::square_clearance(p, geometry_, limit_m, [&](int cx, int cy) {
    if (!geometry_.contains(cx, cy)) return true;
    const std::size_t i = geometry_.index(cx, cy);
    return map_obstacle_[i] != 0 || seen_[i] != 0;
  });
}

void GridPlanner::update_distance(int ox, int oy) {
  const double res = geometry_.resolution;
  const int r = static_cast<int>(std::ceil(cap_m_ / res));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int cx = ox + dx, cy = oy + dy;
      if (!geometry_.contains(cx, cy)) continue;
      const float d = static_cast<float>(res * std::sqrt(static_cast<double>(dx * dx + dy * dy)));
      const std::size_t i = geometry_.index(cx, cy);
      if (d < distance_[i]) {
        distance_[i] = d;
        cost_[i] = cell_cost(d);
      }
    }
}

std::size_t GridPlanner::add_obstacles(std::span<const Eigen::Vector2d> points) {
  std::size_t added = 0;
  for (const auto& p : points) {
    const Eigen::Vector2i c = geometry_.world_to_cell(p);
    if (!geometry_.contains(c.x(), c.y())) continue;
    const std::size_t i = geometry_.index(c.x(), c.y());
    if (map_obstacle_[i] || seen_[i]) continue;
    seen_[i] = 1;
    ++added;
    update_distance(c.x(), c.y());
  }
  return added;
}

float GridPlanner::cell_cost(float distance) const noexcept {
  if (distance < lethal_m_ - kEps) return 0.0f;  // not traversable
  if (options_.inflation_band_m <= 0 || options_.inflation_cost <= 0) return 1.0f;
  const double d = distance - lethal_m_;
  return static_cast<float>(1.0 + options_.inflation_cost * std::max(0.0, 1.0 - d / options_.inflation_band_m));
}

bool GridPlanner::segment_over_cells(const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool map_only,
                                     int start_location) const {
  return traverse(geometry_, a, b, [&](int cx, int cy) {
    if (!geometry_.contains(cx, cy)) return false;
    const std::size_t i = geometry_.index(cx, cy);
    return clear_cell(i, map_only) && allowed(i, start_location);
  });
}

bool GridPlanner::segment_exact(const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool map_only) const {
  auto c = [&](const Eigen::Vector2d& p, double limit) {
    return detail::square_clearance(p, geometry_, limit, [&](int cx, int cy) {
      if (!geometry_.contains(cx, cy)) return true;
      const std::size_t i = geometry_.index(cx, cy);
      return map_obstacle_[i] != 0 || (!map_only && seen_[i] != 0);
    });
  };
  return detail::segment_keeps(a, b, options_.robot_radius_m, c);
}

std::optional<std::size_t> GridPlanner::connect(const Eigen::Vector2d& p, double radius, bool map_only,
                                                int start_location) const {
  // The nearest traversable cell (by centre distance) within `radius` whose centre the robot
  // reaches from p in a straight line without coming closer than its radius to a known obstacle.
  const double res = geometry_.resolution;
  const Eigen::Vector2i c = geometry_.world_to_cell(p);
  const int r = static_cast<int>(std::ceil(radius / res)) + 1;
  std::vector<std::pair<double, std::size_t>> candidates;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int cx = c.x() + dx, cy = c.y() + dy;
      if (!geometry_.contains(cx, cy)) continue;
      const std::size_t i = geometry_.index(cx, cy);
      if (!clear_cell(i, map_only) || !allowed(i, start_location)) continue;
      const double d = (geometry_.cell_center(cx, cy) - p).norm();
      if (d <= radius + res * 0.75) candidates.emplace_back(d, i);
    }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& [d, i] : candidates) {
    const Eigen::Vector2d centre =
        geometry_.cell_center(static_cast<int>(i % static_cast<std::size_t>(geometry_.width)),
                              static_cast<int>(i / static_cast<std::size_t>(geometry_.width)));
    if (segment_over_cells(p, centre, map_only, start_location) || segment_exact(p, centre, map_only)) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> GridPlanner::nearest_clear(const Eigen::Vector2d& p, double radius, bool map_only,
                                                      int start_location) const {
  const double res = geometry_.resolution;
  const Eigen::Vector2i c = geometry_.world_to_cell(p);
  const int r = static_cast<int>(std::ceil(radius / res)) + 1;
  std::optional<std::size_t> best;
  double best_d = radius;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int cx = c.x() + dx, cy = c.y() + dy;
      if (!geometry_.contains(cx, cy)) continue;
      const std::size_t i = geometry_.index(cx, cy);
      const double d = (geometry_.cell_center(cx, cy) - p).norm();
      if (d <= best_d && clear_cell(i, map_only) && allowed(i, start_location)) best = i, best_d = d;
    }
  return best;
}

Plan GridPlanner::plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, bool map_only) {
  Plan out;
  const Eigen::Vector2i sc = geometry_.world_to_cell(start), gc = geometry_.world_to_cell(goal);
  if (!start.allFinite() || !geometry_.contains(sc.x(), sc.y())) {
    out.status = PlanStatus::StartOutside;
    out.reason = "the start " + format_xy(start) + " is outside the map";
    return out;
  }
  if (!goal.allFinite() || !geometry_.contains(gc.x(), gc.y())) {
    out.status = PlanStatus::GoalOutside;
    out.reason = "the goal " + format_xy(goal) + " is outside the map";
    return out;
  }
  const int start_location = forbidden_[geometry_.index(sc.x(), sc.y())];
  const auto goal_location = forbidden_[geometry_.index(gc.x(), gc.y())];
  if (!allowed(geometry_.index(gc.x(), gc.y()), start_location)) {
    out.status = PlanStatus::GoalInaccessible;
    out.reason = "the goal " + format_xy(goal) + " is in '" +
                 forbidden_ids_[static_cast<std::size_t>(goal_location - 1)] + "', which is not accessible";
    return out;
  }
  const auto s = connect(start, options_.start_escape_m, map_only, start_location);
  if (!s) {
    out.status = PlanStatus::StartBlocked;
    out.reason = "the robot at " + format_xy(start) + " is too close to an obstacle to move (clearance " +
                 format_m(clearance(start, 1.0)) + ", radius " + format_m(options_.robot_radius_m) + ")";
    return out;
  }
  // The goal: joined exactly when possible, else the path ends within the tolerance.
  std::optional<std::size_t> g = connect(goal, options_.goal_tolerance_m, map_only, start_location);
  out.goal_exact = g.has_value();
  if (!g) g = nearest_clear(goal, options_.goal_tolerance_m, map_only, start_location);
  if (!g) {
    out.status = PlanStatus::GoalBlocked;
    out.reason = "the goal " + format_xy(goal) + " is in or too close to an obstacle (clearance " +
                 format_m(clearance(goal, 1.0)) + ", the robot needs " + format_m(options_.robot_radius_m) + ")";
    return out;
  }

  // A* (Dijkstra with weight 0) over 8-connected traversable cells, on the precomputed costs.
  const float res = static_cast<float>(geometry_.resolution);
  const int w = geometry_.width, h = geometry_.height;
  if (++generation_ == 0) {
    std::fill(visit_.begin(), visit_.end(), 0u);
    std::fill(closed_.begin(), closed_.end(), 0u);
    generation_ = 1;
  }
  const std::vector<float>& cost = map_only ? map_cost_ : cost_;
  const int gx = static_cast<int>(*g % static_cast<std::size_t>(w)),
            gy = static_cast<int>(*g / static_cast<std::size_t>(w));
  const float hw = static_cast<float>(options_.heuristic_weight) * res, diag = std::sqrt(2.0f) - 1.0f;
  auto heuristic = [&](int x, int y) {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    return hw * (static_cast<float>(std::max(dx, dy)) + diag * static_cast<float>(std::min(dx, dy)));
  };
  struct Entry {
    float f;
    std::uint32_t cell;
    bool operator>(const Entry& o) const noexcept { return f > o.f; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g_[*s] = 0;
  visit_[*s] = generation_;
  parent_[*s] = static_cast<std::uint32_t>(*s);
  open.push({heuristic(static_cast<int>(*s % static_cast<std::size_t>(w)),
                       static_cast<int>(*s / static_cast<std::size_t>(w))),
             static_cast<std::uint32_t>(*s)});
  constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float half_step[8] = {0.5f * res,
                              0.5f * res,
                              0.5f * res,
                              0.5f * res,
                              0.5f * res * std::sqrt(2.0f),
                              0.5f * res * std::sqrt(2.0f),
                              0.5f * res * std::sqrt(2.0f),
                              0.5f * res * std::sqrt(2.0f)};
  bool found = false;
  while (!open.empty()) {
    const std::uint32_t u = open.top().cell;
    open.pop();
    if (closed_[u] == generation_) continue;  // a stale entry
    closed_[u] = generation_;
    ++out.expanded;
    if (u == *g) {
      found = true;
      break;
    }
    const int ux = static_cast<int>(u % static_cast<std::uint32_t>(w)),
              uy = static_cast<int>(u / static_cast<std::uint32_t>(w));
    const float cu = cost[u], gu = g_[u];
    for (int k = 0; k < 8; ++k) {
      const int vx = ux + kDx[k], vy = uy + kDy[k];
      if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
      const std::size_t v = static_cast<std::size_t>(vy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(vx);
      const float cv = cost[v];
      if (cv == 0 || closed_[v] == generation_) continue;  // blocked, or done
      if (forbidden_[v] != 0 && !allowed(v, start_location)) continue;
      const float ng = gu + half_step[k] * (cu + cv);
      if (visit_[v] == generation_ && ng >= g_[v]) continue;
      visit_[v] = generation_;
      g_[v] = ng;
      parent_[v] = u;
      open.push({ng + heuristic(vx, vy), static_cast<std::uint32_t>(v)});
    }
  }
  if (!found) {
    out.status = PlanStatus::NoPath;
    out.reason = "no traversable way from " + format_xy(start) + " to " + format_xy(goal);
    return out;
  }

  // Waypoints: start, the cells, the goal (or the last cell within the tolerance).
  std::vector<Eigen::Vector2d> cells;
  for (std::size_t i = *g;; i = parent_[i]) {
    cells.push_back(geometry_.cell_center(static_cast<int>(i % static_cast<std::size_t>(w)),
                                          static_cast<int>(i / static_cast<std::size_t>(w))));
    if (i == *s) break;
  }
  std::reverse(cells.begin(), cells.end());
  std::vector<Eigen::Vector2d> pts;
  pts.push_back(start);
  pts.insert(pts.end(), cells.begin(), cells.end());
  if (out.goal_exact) pts.push_back(goal);
  if (options_.shorten && pts.size() > 2) {
    // Galloping line of sight: from each kept point, the farthest later point it sees.
    std::vector<Eigen::Vector2d> kept{pts.front()};
    std::size_t a = 0;
    while (a + 1 < pts.size()) {
      auto sees = [&](std::size_t j) { return segment_over_cells(pts[a], pts[j], map_only, start_location); };
      std::size_t lo = a + 1, step = 1;  // pts[a] → pts[a + 1] is always kept (checked when connected)
      while (lo + step < pts.size() && sees(lo + step)) lo += step, step *= 2;
      std::size_t hi = std::min(lo + step, pts.size());  // first index not known to be seen
      while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        if (sees(mid))
          lo = mid;
        else
          hi = mid;
      }
      kept.push_back(pts[lo]);
      a = lo;
    }
    pts.swap(kept);
  }
  // Drop repeated points (the start in its own traversable cell's centre, ...).
  std::vector<Eigen::Vector2d> unique;
  for (const auto& p : pts)
    if (unique.empty() || (p - unique.back()).norm() > 1e-9) unique.push_back(p);
  out.waypoints = std::move(unique);
  for (std::size_t i = 1; i < out.waypoints.size(); ++i)
    out.length_m += (out.waypoints[i] - out.waypoints[i - 1]).norm();
  out.status = PlanStatus::Ok;
  return out;
}

bool GridPlanner::path_clear(std::span<const Eigen::Vector2d> waypoints) const {
  if (waypoints.empty()) return true;
  const Eigen::Vector2i sc = geometry_.world_to_cell(waypoints.front());
  const int start_location = geometry_.contains(sc.x(), sc.y()) ? forbidden_[geometry_.index(sc.x(), sc.y())] : 0;
  // Segments off the cells (joining the exact start or goal) are short: those get the exact test.
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    if (!segment_over_cells(waypoints[i - 1], waypoints[i], false, start_location) &&
        !((waypoints[i] - waypoints[i - 1]).norm() < kExactTestMaxM &&
          segment_exact(waypoints[i - 1], waypoints[i], false)))
      return false;
  return true;
}

}  // namespace qaview::sim

#pragma once
/// @file
/// A global planner on a 2D grid, as nav2's NavFn / Smac 2D planners: A* (or Dijkstra) over the
/// 8-connected cells of what the robot KNOWS — M2D plus the obstacles its sensors have seen —
/// inflated by the robot's radius, never through locations that are `accessible: false` (unless
/// allowed), and shortened by line-of-sight.
///
/// Safety rule (why the inflation is `radius + margin`): a cell is traversable when the distance
/// from its centre to the centre of every obstacle cell (M2D occupied or unknown, or seen) is at
/// least radius + clearance_margin_m. Every point of a path segment lies within half a cell
/// diagonal of a traversable cell it passes through, and every point of an obstacle cell within
/// half a diagonal of its centre, so with a margin >= one cell diagonal (0.0707 m at 0.05 m) the
/// robot's disc never touches a known obstacle cell while it follows the path. The segments
/// that join the exact start and goal to the grid are checked exactly instead.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "qaview/core/validation.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::sim {

/// Options of the planner.
struct GridPlannerOptions {
  double robot_radius_m = 0.3;        ///< the robot's footprint radius, metres, > 0
  double clearance_margin_m = 0.075;  ///< inflation beyond the radius, metres, >= 0 (see the safety rule)
  double inflation_band_m = 0.5;      ///< width of the soft cost band beyond the inflation, metres, >= 0
  double inflation_cost =
      3.0;  ///< extra cost per metre next to the inflation, falling linearly to 0 across the band, >= 0
  double heuristic_weight = 1.0;  ///< A* heuristic weight: 1 = A*, 0 = Dijkstra, in [0, 1]
  double goal_tolerance_m =
      0.25;                     ///< how far from a goal that is too close to obstacles the path may end, metres, >= 0
  double start_escape_m = 0.5;  ///< how far the robot may go to leave a start too close to obstacles, metres, >= 0
  bool allow_inaccessible = false;  ///< plan through locations that are `accessible: false`
  bool shorten = true;              ///< replace the cell path by line-of-sight segments

  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Why a plan has no path.
enum class PlanStatus {
  Ok,
  StartOutside,      ///< the start is outside the map
  StartBlocked,      ///< the start is in or too close to an obstacle, with no way out
  GoalOutside,       ///< the goal is outside the map
  GoalInaccessible,  ///< the goal lies in a location that is `accessible: false`
  GoalBlocked,       ///< the goal is in or too close to an obstacle (beyond the tolerance)
  NoPath,            ///< start and goal are not connected through traversable cells
};

/// A plan: waypoints from the start (exactly) to the goal (exactly, or within the tolerance).
struct Plan {
  PlanStatus status = PlanStatus::NoPath;
  std::vector<Eigen::Vector2d> waypoints;  ///< map frame, metres; first = start
  double length_m = 0;                     ///< polyline length, metres
  bool goal_exact = false;                 ///< the last waypoint is the goal itself
  std::size_t expanded = 0;                ///< cells the search expanded
  std::string reason;                      ///< why it failed (empty when Ok)
  bool ok() const noexcept { return status == PlanStatus::Ok; }
};

/// Short name of a status: `ok`, `start_outside`, `start_blocked`, `goal_outside`,
/// `goal_inaccessible`, `goal_blocked`, `no_path`.
std::string to_string(PlanStatus status);

/// The planner with its knowledge of the floor. Not thread-safe (plan() reuses its buffers).
class GridPlanner {
public:
  /// Knows the map's occupied and unknown cells as obstacles and the inaccessible locations of
  /// `semantics`. Throws InvalidArgument naming the field of invalid options.
  GridPlanner(const world::OccupancyMap& map, const world::SemanticMap& semantics, GridPlannerOptions options = {});

  const GridPlannerOptions& options() const noexcept { return options_; }
  const world::MapGeometry& geometry() const noexcept { return geometry_; }

  /// Marks the cells of these map-frame points as obstacles (seen ones); points outside the map
  /// are ignored. Returns the number of cells newly marked.
  std::size_t add_obstacles(std::span<const Eigen::Vector2d> points);
  /// Cells marked by add_obstacles() (not the map's), row-major, 1 = seen obstacle.
  const std::vector<std::uint8_t>& seen_obstacles() const noexcept { return seen_; }

  /// Plans from `start` to `goal` (map frame) on what is known. With `map_only`, seen obstacles
  /// are ignored (to tell what blocks the way).
  Plan plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, bool map_only = false);
  /// True when the polyline still keeps the robot clear of every known obstacle (e.g. after
  /// add_obstacles()).
  bool path_clear(std::span<const Eigen::Vector2d> waypoints) const;

  /// True when M2D has an obstacle (occupied or unknown) at the cell containing `p`, or `p` is
  /// outside the map.
  bool map_obstacle_at(const Eigen::Vector2d& p) const noexcept;
  /// True when the cell is traversable (in the grid, clear by radius + margin, not forbidden).
  bool traversable(int cx, int cy) const noexcept;
  /// Exact distance from `p` to the nearest known obstacle cell (a square), searched up to
  /// `limit_m` metres (returned when nothing is closer).
  double clearance(const Eigen::Vector2d& p, double limit_m) const;
  /// The id of the inaccessible location containing `p`, or empty.
  std::string inaccessible_location_at(const Eigen::Vector2d& p) const;

private:
  bool clear_cell(std::size_t i, bool map_only) const noexcept;
  bool allowed(std::size_t i, int start_location) const noexcept;
  bool segment_over_cells(const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool map_only, int start_location) const;
  bool segment_exact(const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool map_only) const;
  std::optional<std::size_t> connect(const Eigen::Vector2d& p, double radius, bool map_only, int start_location) const;
  std::optional<std::size_t> nearest_clear(const Eigen::Vector2d& p, double radius, bool map_only,
                                           int start_location) const;
  float cell_cost(float distance) const noexcept;
  void update_distance(int ox, int oy);

  GridPlannerOptions options_;
  world::MapGeometry geometry_;
  std::vector<std::uint8_t> map_obstacle_;  // occupied or unknown in M2D
  std::vector<std::uint8_t> seen_;          // seen obstacles
  std::vector<float> map_distance_;         // metres from the cell centre to the nearest M2D obstacle centre (capped)
  std::vector<float> distance_;             // ... to the nearest known (M2D or seen) obstacle centre (capped)
  std::vector<float> map_cost_, cost_;      // cost per metre of a cell on M2D / on what is known; 0 = not traversable
  std::vector<std::int32_t> forbidden_;     // index + 1 of the inaccessible location owning the cell, 0 = none
  std::vector<std::string> forbidden_ids_;
  double lethal_m_ = 0, cap_m_ = 0;
  // Search buffers, reused.
  std::vector<float> g_;
  std::vector<std::uint32_t> parent_, visit_, closed_;
  std::uint32_t generation_ = 0;
};

}  // namespace qaview::sim

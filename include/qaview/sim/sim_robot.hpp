#pragma once
/// @file
/// A simulated differential-drive robot that implements execution::Navigator in a TrueWorld.
///
/// Motion: the robot follows its plan's polyline exactly: it turns in place (at most
/// max_turn_rps) to face the next waypoint, drives straight to it (at most max_speed_mps), and at
/// the end turns to the goal's yaw. It plans on what it knows (GridPlanner: M2D plus the
/// obstacles its depth camera has seen, never through `accessible: false` locations unless
/// allowed), re-plans when a newly seen obstacle blocks the rest of the path, and fails with a
/// reason when no path is left. A closed door is not in M2D: it is found only when seen.
///
/// The truth is the law: before every motion step the robot's disc (radius_m, from the floor to
/// height_m) is checked against the TRUE occupied voxels along the whole step; a step that would
/// touch one is not taken — the robot stops, learns the cells it touched ("bumper") and re-plans.
/// So the robot never overlaps a true obstacle, whatever it knows.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/sim/grid_planner.hpp"
#include "qaview/sim/true_world.hpp"
#include "qaview/world/occupancy_map.hpp"
#include "qaview/world/semantic_map.hpp"

namespace qaview::sim {

/// Options of the robot. Defaults: the paper's robot (0.5 m/s, 1 rad/s, radius 0.3 m).
struct RobotOptions {
  double radius_m = 0.3;                ///< footprint radius, metres, > 0 (world.yaml `robot.radius_m`)
  double height_m = 1.4;                ///< top of the robot, metres, > 0: true voxels below it collide
  double max_speed_mps = 0.5;           ///< forward speed, m/s, > 0
  double max_turn_rps = 1.0;            ///< turn rate, rad/s, > 0
  double heading_tolerance_rad = 1e-3;  ///< drives once facing the waypoint within this, radians, > 0
  double min_obstacle_height_m = 0.1;   ///< depth points below this height are floor, not obstacles, metres
  double floor_z_m = 0.0;               ///< height of the floor in the map frame, metres
  /// The planner; its robot_radius_m is replaced by radius_m.
  GridPlannerOptions planner;

  /// std::nullopt when valid, else the field at fault and why (planner fields as `planner.…`).
  Validation validate() const;
};

/// Counters of one robot's life.
struct RobotStats {
  std::uint64_t goals = 0;        ///< goals received
  std::uint64_t plans = 0;        ///< plans made (first plans and re-plans)
  std::uint64_t replans = 0;      ///< re-plans because a seen obstacle blocked the path
  std::uint64_t bumps = 0;        ///< steps refused because they would have touched the truth
  std::uint64_t frames_seen = 0;  ///< depth frames observed
  double distance_m = 0;          ///< driven, metres
  double turned_rad = 0;          ///< turned in place, radians (absolute)
};

/// The simulated robot base with its planner. Not thread-safe; the Simulation drives it.
class SimRobot final : public execution::Navigator {
public:
  /// A robot at `start` on `map` / `semantics` (copied into its planner) in `truth` (which must
  /// outlive it). Throws InvalidArgument naming the field of invalid options, and
  /// InvalidArgument(`start`) when the start is outside the map or its disc touches a true obstacle.
  SimRobot(const world::OccupancyMap& map, const world::SemanticMap& semantics, const TrueWorld& truth,
           execution::Pose2D start, RobotOptions options = {});

  // execution::Navigator
  std::uint64_t send_goal(const execution::Pose2D& goal) override;
  execution::NavigationState state() const override { return state_; }
  void cancel() override;
  execution::Pose2D pose() const override { return pose_; }

  /// Moves for `dt` seconds (>= 0) toward the goal, if any.
  void step(double dt);
  /// Learns the obstacles of a depth frame (points between min_obstacle_height_m and height_m
  /// above the floor) and re-plans when they block the rest of the path.
  void observe(const execution::DepthFrame& frame);

  /// The rest of the current path (from the robot's position), map frame; empty when idle.
  std::vector<Eigen::Vector2d> remaining_path() const;
  /// Every position the robot has been at after a step that moved it, from the start.
  const std::vector<execution::Pose2D>& trajectory() const noexcept { return trajectory_; }
  const RobotStats& stats() const noexcept { return stats_; }
  const RobotOptions& options() const noexcept { return options_; }
  const GridPlanner& planner() const noexcept { return planner_; }
  /// Exact distance from `p` to the nearest true obstacle column (voxels between the floor and
  /// height_m), up to `limit_m`.
  double true_clearance(const Eigen::Vector2d& p, double limit_m = 1.0) const;

private:
  enum class Phase { Idle, Turning, Driving, FinalTurn };
  void plan_to_goal(bool replan);
  void fail(std::string reason);
  std::string blocked_reason(const Plan& failed);
  std::string label_near(const Eigen::Vector2d& p, double reach_m, bool off_map) const;
  bool step_is_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  const TrueWorld* truth_;
  RobotOptions options_;
  GridPlanner planner_;
  std::shared_ptr<const ObstacleColumns> columns_;  // what the robot's body collides with

  execution::Pose2D pose_;
  execution::NavigationState state_;
  execution::Pose2D goal_;
  std::vector<Eigen::Vector2d> path_;  // waypoints after the robot's position
  Phase phase_ = Phase::Idle;
  int bumps_this_goal_ = 0;
  std::vector<execution::Pose2D> trajectory_;
  RobotStats stats_;
};

}  // namespace qaview::sim

#pragma once
/// @file
/// A patrol: the robot drives through goals in order for no question at all, and the recorder
/// keeps the images of the viewpoints it passes (the paper's second scenario). Drives any robot
/// through the interfaces of execution/robot.hpp; depth frames update an M3D when one is given,
/// so that recall scores on the latest map.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/memory/recorder.hpp"
#include "qaview/topology/topological_map.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::memory {

/// Options of patrol().
struct PatrolOptions {
  double tick_s = 0.1;               ///< how often the pose is observed, robot-clock seconds, > 0
  double goal_timeout_s = 300;       ///< a goal not reached in this long is given up, seconds, > 0
  double max_time_s = 7200;          ///< the whole patrol's budget, seconds, > 0
  double floor_z_m = 0.0;            ///< depth returns below floor_z_m + ground_clearance_m are floor ...
  double ground_clearance_m = 0.05;  ///< ... (they clear space, as in execution::LiveScorerOptions), metres
  Validation validate() const;
};

/// One goal of a patrol and how it ended.
struct PatrolLeg {
  execution::Pose2D goal;
  execution::NavigationStatus status = execution::NavigationStatus::Idle;
  std::string reason;   ///< why it failed, when it did
  double end_time = 0;  ///< robot-clock seconds since the patrol's start
};

/// What a patrol did.
struct PatrolResult {
  std::vector<PatrolLeg> legs;
  std::vector<execution::Pose2D> path;  ///< one pose per tick the robot moved
  double distance_m = 0;
  double time_s = 0;         ///< robot-clock seconds
  std::size_t frames = 0;    ///< depth frames integrated into the M3D
  bool cancelled = false;    ///< the cancel flag ended it
  bool out_of_time = false;  ///< max_time_s ended it
};

/// Drives `robot` to each goal in turn (a failed or timed-out goal is skipped), calls
/// `recorder.observe()` at every tick, and inserts every depth frame into `voxels` when not null
/// (the recorder's M3D version is then the memory's). Throws only the robot's interfaces' errors
/// and InvalidArgument for invalid options; a set `cancel` stops it within a tick.
PatrolResult patrol(execution::Robot robot, const std::vector<execution::Pose2D>& goals, Recorder& recorder,
                    world::VoxelMap* voxels, const PatrolOptions& options = {},
                    const std::atomic<bool>* cancel = nullptr);

/// Goals through map-frame points (x, y), each facing the next (the last keeps the heading of the
/// leg before it). Throws InvalidArgument (`route`) for an empty list.
std::vector<execution::Pose2D> route_goals(const std::vector<Eigen::Vector2d>& points);
/// `count` places drawn at random (seeded, without repetition while places remain) as goals,
/// each facing the next.
std::vector<execution::Pose2D> random_place_goals(const topology::TopologicalMap& map, int count, std::uint64_t seed);
/// Every place once, nearest first from `start` (a greedy tour), each facing the next.
std::vector<execution::Pose2D> tour_goals(const topology::TopologicalMap& map, const execution::Pose2D& start);

}  // namespace qaview::memory

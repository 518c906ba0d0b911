#pragma once
/// @file
/// The `nearest` baseline of Experiment I: no scoring at all, the robot drives to the viewpoint
/// nearest the location's centre that faces it (the next one when navigation fails) and takes
/// the image there.

#include <atomic>
#include <span>
#include <string>
#include <vector>

#include "qaview/base/scene.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/topology/topological_map.hpp"

namespace qaview::experiment {

/// Options of the nearest baseline. Defaults: those of execution::ExecutorOptions where they
/// share a meaning.
struct NearestOptions {
  /// A viewpoint faces the centre when the centre lies within this half-angle of its yaw, degrees,
  /// in (0, 180]. Default: half the paper camera's 97° horizontal field of view.
  double max_bearing_deg = 48.5;
  double min_distance_m = 0.5;       ///< viewpoints nearer the centre than this do not face it, metres, >= 0
  int max_goals = 1000;              ///< goals tried before the run ends `unreachable`, >= 1
  double tick_s = 0.1;               ///< loop period (robot clock seconds), > 0
  double max_time_s = 900;           ///< time budget (robot clock seconds), > 0
  double navigation_timeout_s = 60;  ///< a goal with no movement for this long counts as failed, seconds, > 0
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// The centre of a location: the middle of its area's bounding box (session::default_starts()
/// uses the same for the reception). Throws InvalidArgument (`location`) for an unknown location
/// or one without an area, or a scene without a world.
Eigen::Vector2d location_centre(const base::Scene& scene, const std::string& location);

/// The scene's viewpoints that face `centre` (see NearestOptions), nearest first (ties in the
/// map's order).
std::vector<topology::Viewpoint> facing_viewpoints(const base::Scene& scene, const Eigen::Vector2d& centre,
                                                   const NearestOptions& options = {});

/// Drives `robot` to the first of `candidates` the navigator reaches (skipping places that
/// failed, at most `max_goals` goals) and captures the image there. The result has the
/// executor's meaning: status Answered (with `image` and `final_viewpoint`), Unreachable (every
/// goal tried failed), NothingVisible (no candidate), TimeBudget or Cancelled; `path`,
/// `distance_m`, `sim_time_s`, `goal_changes` (goals after the first) and `unreachable_places` as
/// the executor fills them. Throws InvalidArgument for invalid options and the robot's
/// interfaces' errors.
execution::ExecutorResult drive_to_first_reached(std::span<const topology::Viewpoint> candidates,
                                                 execution::Robot robot, const NearestOptions& options = {},
                                                 const std::atomic<bool>* cancel = nullptr);

/// drive_to_first_reached() over facing_viewpoints(location_centre(scene, location)). Throws as
/// location_centre() and drive_to_first_reached().
execution::ExecutorResult drive_to_nearest(const base::Scene& scene, const std::string& location,
                                           execution::Robot robot, const NearestOptions& options = {},
                                           const std::atomic<bool>* cancel = nullptr);

}  // namespace qaview::experiment

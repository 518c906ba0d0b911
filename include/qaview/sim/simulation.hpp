#pragma once
/// @file
/// A simulated robot in a true world, handed out as the execution::Robot bundle the closed loop
/// drives: a Navigator (SimRobot), a DepthSensor (the depth camera at a rate in simulated time),
/// a Camera (the colour camera) and a Clock whose sleep_until() advances the simulated world.
///
/// Time advances only through the clock, in steps of time_step_s: each step moves the robot
/// (checked against the truth), and whenever a depth frame is due it is rendered at the robot's
/// pose, given to the robot's planner and queued for DepthSensor::poll(). Everything is
/// deterministic for a seed: the same options, truth, start and calls give the same run —
/// unless SimulationOptions::real_time paces the world by the caller's wall time.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/sim/depth_camera.hpp"
#include "qaview/sim/rgb_camera.hpp"
#include "qaview/sim/sim_robot.hpp"
#include "qaview/sim/true_world.hpp"
#include "qaview/world/world.hpp"

namespace qaview::sim {

/// Faults to inject, for testing what drives the robot (all off by default).
struct SimulationFaults {
  bool navigation_never_reports = false;  ///< goals stay Active forever and the robot does not move
  bool depth_nan_points = false;          ///< every depth frame also carries NaN points
  bool depth_far_points = false;          ///< every depth frame also carries points far outside any octree
  bool camera_fails = false;              ///< Camera::capture() throws qaview::Error
};

/// Options of a simulation. Defaults: the paper's robot and cameras.
struct SimulationOptions {
  RobotOptions robot;
  DepthCameraOptions depth;
  RgbCameraOptions rgb;
  double depth_rate_hz = 2.0;          ///< depth frames per simulated second, > 0
  bool depth_noise = true;             ///< depth noise on (seeded by `seed`)
  double time_step_s = 0.02;           ///< motion step, simulated seconds, > 0
  std::uint64_t seed = 0;              ///< seed of everything random (the depth noise)
  std::size_t max_queued_frames = 64;  ///< frames kept for poll(); older ones are dropped, >= 1
  /// Paced in real time: the clock's sleep_until(t) first charges the wall time the caller spent
  /// since the previous sleep_until returned (the robot's own computation, not the simulator's
  /// rendering), i.e. it advances the world to max(t, now() + that time); the first call charges
  /// nothing. Frames due meanwhile are rendered at their due times and queue, so a loop slower
  /// than its camera sees a backlog (and drops frames, ExecutorOptions::max_frame_lag_s) as on a
  /// real robot. A run then depends on the machine and its load: not deterministic, for
  /// benchmarks and demos. Between two runs the caller's idle time is charged too (the world runs
  /// on, as a real robot's does). Default false: simulated time passes only as asked.
  bool real_time = false;
  SimulationFaults faults;

  /// The robot's radius and the colour camera from a world manifest, the rest default.
  static SimulationOptions from_manifest(const world::WorldManifest& manifest);
  /// std::nullopt when valid, else the field at fault and why (e.g. `robot.max_speed_mps`).
  Validation validate() const;
};

/// The simulated robot, its sensors and its clock. Move-only; the references robot() hands out
/// stay valid for the simulation's lifetime (also across moves).
class Simulation {
public:
  /// A robot at `start` on `map` / `semantics` in `truth`. Throws InvalidArgument naming the field
  /// of invalid options, `start` when the start is outside the map or overlaps a true obstacle,
  /// and `truth` when the truth does not overlap the map.
  Simulation(const world::OccupancyMap& map, const world::SemanticMap& semantics,
             std::shared_ptr<const TrueWorld> truth, execution::Pose2D start, SimulationOptions options = {});
  /// The same in a loaded world.
  Simulation(const world::World& world, std::shared_ptr<const TrueWorld> truth, execution::Pose2D start,
             SimulationOptions options);
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  ~Simulation();

  /// The four interfaces the closed loop drives.
  execution::Robot robot();
  SimRobot& navigator() noexcept;
  const SimRobot& navigator() const noexcept;
  execution::Clock& clock() noexcept;
  execution::DepthSensor& depth_sensor() noexcept;
  execution::Camera& camera() noexcept;

  const TrueWorld& truth() const noexcept;
  const DepthCamera& depth_camera() const noexcept;
  const RgbCamera& rgb_camera() const noexcept;
  const SimulationOptions& options() const noexcept;

  /// Simulated seconds since the start.
  double now() const noexcept;
  /// Advances the world step by step until now() >= t (a t in the past does nothing).
  void advance_to(double t);
  /// The colour image (with labels) at the robot's pose now; Camera::capture() returns its
  /// picture. Throws qaview::Error when faults.camera_fails.
  RgbFrame capture_frame();
  /// The last image captured, if any.
  const std::optional<RgbFrame>& last_capture() const noexcept;
  /// The last depth image rendered, if any.
  const std::optional<DepthImage>& last_depth_image() const noexcept;
  /// Depth frames rendered so far (including dropped ones).
  std::size_t frames_rendered() const noexcept;
  /// Depth frames dropped because nobody polled them.
  std::size_t frames_dropped() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A simulation from the first of `starts` at which the robot fits in the truth (the others are
/// refused by the simulation's own check, InvalidArgument `start`), or nullptr when none does.
/// Every other error propagates.
std::unique_ptr<Simulation> first_fitting_simulation(const world::World& world, std::shared_ptr<const TrueWorld> truth,
                                                     std::span<const execution::Pose2D> starts,
                                                     const SimulationOptions& options);

}  // namespace qaview::sim

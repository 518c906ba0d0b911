#pragma once
/// @file
/// The robot as qaview drives it: a Navigator, a DepthSensor, a Camera and a Clock.
///
/// These four small interfaces are all a closed loop over a robot needs from its stack (the
/// loop itself: execution::Executor, executor.hpp). A simulator or a ROS 2 adapter over nav2
/// implements them; how a nav2 adapter would map them: docs/design/robot-interfaces.md.
/// Frames and units follow REP-103 / REP-105:
/// - every pose and point is in the **map frame** (the frame of M2D, MS and M3D), metres;
/// - yaw is counter-clockwise from +x, radians;
/// - a sensor's pose is map ← optical frame: z forward, x right, y down (REP-103 `_optical`);
/// - time stamps are seconds on the robot's Clock (any epoch, monotonic).
/// None of the methods may be called from more than one thread at a time.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qaview/core/validation.hpp"
#include "qaview/render/image.hpp"

namespace qaview::execution {

/// A robot pose on the floor: map-frame position (metres) and yaw (radians, CCW from +x).
struct Pose2D {
  double x = 0;
  double y = 0;
  double theta = 0;
  friend bool operator==(const Pose2D&, const Pose2D&) = default;
};

/// The time source of a run. A real robot's clock sleeps in real time; a simulation's clock
/// advances the simulated world, so a run is deterministic and faster than real time.
class Clock {
public:
  virtual ~Clock() = default;
  /// Current time, seconds (monotonic, any epoch).
  virtual double now() const = 0;
  /// Returns when now() >= t: a real clock sleeps, a simulated one advances its world to t.
  /// A t in the past returns at once.
  virtual void sleep_until(double t) = 0;
};

/// Clock over std::chrono::steady_clock, for robots that run in real time.
class SteadyClock final : public Clock {
public:
  double now() const override;
  void sleep_until(double t) override;
};

/// What a navigation goal is doing.
enum class NavigationStatus {
  Idle,       ///< no goal was sent yet
  Active,     ///< driving to the goal
  Reached,    ///< at the goal pose (position and yaw within the navigator's tolerance)
  Failed,     ///< the navigator gave up: NavigationState::reason says why (no path, blocked, timeout)
  Cancelled,  ///< cancel() was called, or a newer goal replaced it
};

/// Short name of a status: `idle`, `active`, `reached`, `failed`, `cancelled`.
std::string to_string(NavigationStatus status);

/// The state of the latest goal.
struct NavigationState {
  NavigationStatus status = NavigationStatus::Idle;
  std::uint64_t goal_id = 0;  ///< the id send_goal() returned for it (0 before any goal)
  std::string reason;         ///< why it failed (Failed only), e.g. "no path: door_cse101 is closed"
};

/// Drives the robot base to poses (nav2's NavigateToPose).
class Navigator {
public:
  virtual ~Navigator() = default;
  /// Sends a goal: drive to (x, y) and turn to theta, map frame. Replaces the current goal, if
  /// any (nav2 preempts). Returns the goal's id (> 0, increasing).
  virtual std::uint64_t send_goal(const Pose2D& goal) = 0;
  /// The state of the most recent goal.
  virtual NavigationState state() const = 0;
  /// Cancels the current goal; state() then reports Cancelled. No effect when there is none.
  virtual void cancel() = 0;
  /// The robot's current pose estimate (base frame in the map frame).
  virtual Pose2D pose() const = 0;
};

/// One depth frame as a point cloud in the map frame.
struct DepthFrame {
  double stamp = 0;                     ///< seconds, on the robot's Clock
  Eigen::Vector3d origin{0, 0, 0};      ///< sensor origin, map frame, metres
  std::vector<Eigen::Vector3f> points;  ///< returns (end points of the rays that hit), map frame
  double max_range_m = 4.5;             ///< the sensor's range: space beyond it was not observed
};

/// Pinhole intrinsics of a depth or colour image (pixels; principal point from the top-left
/// corner of the image, x right, y down).
struct PinholeIntrinsics {
  int width = 160;
  int height = 120;
  double fx = 0, fy = 0;  ///< focal lengths, pixels
  double cx = 0, cy = 0;  ///< principal point, pixels

  /// The intrinsics of an image whose edge pixels' centres lie at ± hfov/2 and ± vfov/2 (degrees,
  /// in (0, 180)). Throws InvalidArgument naming the field for a size < 1 or a field of view out
  /// of range.
  static PinholeIntrinsics from_fov(int width, int height, double hfov_deg, double vfov_deg);
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// Back-projects a depth image (metres along the optical axis, row-major, top row first; 0 or a
/// non-finite value = no return) seen from `sensor_pose` (map ← optical frame) into a DepthFrame:
/// pixel (u, v) with depth d becomes the point sensor_pose · (d·(u − cx)/fx, d·(v − cy)/fy, d).
/// Depths below `min_range_m` or whose ray length exceeds `max_range_m` are dropped (no return).
/// Throws InvalidArgument when depth.size() != width · height or the intrinsics are invalid.
DepthFrame back_project(std::span<const float> depth_m, const PinholeIntrinsics& intrinsics,
                        const Eigen::Isometry3d& sensor_pose, double stamp, double min_range_m = 0.0,
                        double max_range_m = 4.5);

/// A colour image with where and when it was taken.
struct CameraImage {
  render::Image image;                                     ///< RGB, top row first
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< map ← camera optical frame
  double stamp = 0;                                        ///< seconds, on the robot's Clock
};

/// The robot's colour camera (the one whose image answers the question).
class Camera {
public:
  virtual ~Camera() = default;
  /// The image the camera sees now. Throws qaview::Error when the camera cannot deliver one.
  virtual CameraImage capture() = 0;
};

/// A depth camera (or any range sensor) whose frames update M3D.
class DepthSensor {
public:
  virtual ~DepthSensor() = default;
  /// The oldest frame not yet returned, or nullopt when no new frame has arrived. Never blocks.
  virtual std::optional<DepthFrame> poll() = 0;
};

class Detector;  // detector.hpp

/// The four interfaces of one robot, as the executor takes them (non-owning), and optionally a
/// detector of what its images show (then the executor looks until sure: docs/design/verdict.md).
struct Robot {
  Navigator& navigator;
  DepthSensor& depth;
  Camera& camera;
  Clock& clock;
  Detector* detector = nullptr;  ///< null: the image of v* is the answer (the paper)
};

/// Map ← optical frame of a camera on a robot at `pose`: centre at height `height_m` above the
/// floor (plus the pose's position), looking along the robot's yaw, pitched up by `pitch_rad`.
Eigen::Isometry3d camera_pose(const Pose2D& pose, double height_m, double pitch_rad = 0.0);

}  // namespace qaview::execution

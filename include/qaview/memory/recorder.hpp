#pragma once
/// @file
/// Recording into the image memory while the robot drives for any reason: a viewpoint is
/// *visited* when the robot passes within a position and yaw tolerance of it; the camera's image
/// is then taken and recorded with the pose, the time and the M3D version. Feed it poses
/// (observe()), the executor's events (events(): every task records, not only answering), or
/// images a robot stack took itself (record()).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "qaview/core/validation.hpp"
#include "qaview/execution/executor.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/memory/image_memory.hpp"
#include "qaview/topology/topological_map.hpp"

namespace qaview::memory {

/// When a pass counts as a visit.
struct RecorderOptions {
  /// The robot is within this distance of the viewpoint's position, metres, > 0. 0.5 m: about
  /// half the spacing of the places along the example building's corridors (the topological
  /// map's places lie across a corridor too, so a pass along its centre line comes within 0.5 m
  /// of about one place a metre), and 5 ticks of driving at 0.5 m/s with 0.1 s ticks.
  double position_tolerance_m = 0.5;
  /// ... and its yaw within this of the viewpoint's, degrees, in (0, 180]. 22.5°: half the
  /// spacing of 8 yaws per place (of 12 yaws, the nearer of two), so a pass visits the viewpoint
  /// of a place that looks its way.
  double yaw_tolerance_deg = 22.5;
  /// A visited viewpoint is visited again only after the robot was farther than
  /// leave_factor × the tolerances (a robot that stands still records once), >= 1.
  double leave_factor = 1.5;
  std::string source = "task";  ///< recorded as Observation::source
  /// The path driven is kept too (ImageMemory::track, for the Fig. 6 picture): a pose joins it
  /// when the robot moved this far from the last one kept, metres, > 0 ...
  double track_step_m = 0.25;
  double track_turn_deg = 30;  ///< ... or turned this far, degrees, > 0
  bool track = true;           ///< false: no track
  Validation validate() const;
};

/// Robot-clock seconds → UNIX seconds of a record. Default: the system clock at recording.
using TimeMapping = std::function<double(double robot_stamp)>;

/// What a recorder did.
struct RecorderStats {
  std::size_t visits = 0;    ///< viewpoints entered
  std::size_t recorded = 0;  ///< of which recorded
  std::size_t failures = 0;  ///< captures or writes that failed (last_error says why)
  std::string last_error;
  double capture_s = 0;  ///< wall seconds in Camera::capture()
  /// Wall seconds recording each image (encode, hash, write, commit), in order, for the benchmark.
  std::vector<double> record_s;
};

/// An Observation of an image taken at viewpoint `v` with the robot at `pose`: the viewpoint's
/// id, place and pose filled in, the rest (time, stamps, source) left to the caller.
Observation observation_at(const topology::Viewpoint& v, const execution::Pose2D& pose);

/// Records the viewpoints a robot passes. Not thread-safe; the memory, camera and viewpoints
/// must outlive it.
class Recorder {
public:
  /// Throws InvalidArgument for invalid options or a read-only memory.
  Recorder(ImageMemory& memory, std::vector<topology::Viewpoint> viewpoints, execution::Camera& camera,
           RecorderOptions options = {}, TimeMapping time = {});

  /// The robot is at `pose` at robot time `stamp`: for every viewpoint entered (at most one per
  /// place: the nearest in yaw), takes the camera's image and records it. Failures (camera,
  /// disk) are counted in stats(), never thrown, so a task is not stopped by its memory.
  std::vector<Observation> observe(const execution::Pose2D& pose, double stamp);
  /// Records an image taken by the caller at `pose` as a visit of `viewpoint`. Throws the
  /// memory's errors.
  Observation record(const topology::Viewpoint& viewpoint, const execution::CameraImage& image,
                     const execution::Pose2D& pose);
  /// An executor event callback that observes the pose of every event (Moved, FrameIntegrated,
  /// ...) and then calls `next` (if set).
  execution::EventCallback events(execution::EventCallback next = {});
  /// Writes the track poses kept since the last write (done at every record and every 32 poses;
  /// the destructor does it too). Failures are counted in stats(), never thrown.
  void flush_track();
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// The M3D version written into the records from now on (default: the memory's).
  void set_m3d_version(std::int64_t version) noexcept { m3d_version_ = version; }
  const RecorderStats& stats() const noexcept { return stats_; }
  const RecorderOptions& options() const noexcept { return options_; }

private:
  ImageMemory& memory_;
  std::vector<topology::Viewpoint> viewpoints_;
  std::vector<char> inside_;  ///< per viewpoint: visited and not yet left
  execution::Camera& camera_;
  RecorderOptions options_;
  TimeMapping time_;
  std::int64_t m3d_version_ = 0;
  RecorderStats stats_;
  std::vector<TrackPoint> track_;                ///< not yet written
  std::optional<execution::Pose2D> last_track_;  ///< the last pose kept
};

}  // namespace qaview::memory

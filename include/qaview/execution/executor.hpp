#pragma once
/// @file
/// The closed loop (the paper's Fig. 1 b–c, Sec. IV-A): drive toward v*, integrate the depth
/// frames into M3D (dropping those it cannot keep up with: ExecutorOptions::max_frame_lag_s),
/// re-estimate v* on the updated map, change the goal when another viewpoint is clearly better,
/// and once v* is reached and stays v* over the frames seen there, take the image that answers
/// the question. Drives any robot through the interfaces of robot.hpp; knows nothing
/// of simulation. Design notes: docs/design/executor.md.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "qaview/base/query.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/live_scorer.hpp"
#include "qaview/execution/presence.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/execution/verdict.hpp"

namespace qaview::execution {

/// Options of the executor. Defaults: the paper's scoring (Eq. 3), and values chosen on the
/// example building (docs/design/executor.md says why).
struct ExecutorOptions {
  LiveScorerOptions live;  ///< combination, ray casting, ground clearance, accessibility
  /// Hysteresis: the goal changes only when another viewpoint's score exceeds the current goal's
  /// by this fraction (0.15 = 15 %), or the goal's score fell to 0, so the robot does not
  /// oscillate between near-equal viewpoints. In [0, 10].
  double hysteresis = 0.15;
  /// Loop period (robot clock seconds), > 0. A tick that overran its period does not make the
  /// next ones run back to back: the next tick is at max(previous tick + tick_s, now).
  double tick_s = 0.1;
  /// Back-pressure. At each tick the loop polls every frame the DepthSensor has (once: frames
  /// arriving while it integrates wait for the next tick) and integrates them oldest first, but
  /// drops a frame that is older than this on the robot's clock (clock.now() − stamp, read before
  /// each frame) when a newer frame waits behind it; the newest frame of a tick is always
  /// integrated. A sensor faster than the integration thus costs frames (counted in
  /// ExecutorTiming::frames_dropped), never a loop that falls behind the clock. Seconds, finite
  /// and > 0.
  double max_frame_lag_s = 0.25;
  /// Depth frames integrated at v* (after the navigator reports it reached) with v* unchanged
  /// before the image is taken, >= 0.
  int settle_frames = 2;
  double max_time_s = 900;       ///< time budget (robot clock seconds from the start), > 0
  double max_distance_m = 2000;  ///< distance budget (metres driven), > 0
  /// A goal that stays active while the robot moves less than `progress_m` (and turns less than
  /// `progress_rad`) for this long counts as failed (a navigator that never reports), > 0 seconds.
  double navigation_timeout_s = 60;
  /// Progress toward a goal, for navigation_timeout_s: a move of more than this far (metres) or a
  /// turn of more than `progress_rad` (radians) since the last progress, > 0 and <= 10.
  double progress_m = 0.05;
  double progress_rad = 0.05;
  /// A tick whose pose moved more than this far (metres) or turned more than `moved_rad`
  /// (radians) adds the pose to the path and emits EventKind::Moved, >= 0 and <= 10: about the
  /// noise of a standing robot's localisation.
  double moved_m = 0.01;
  double moved_rad = 0.01;
  /// Look-until-sure, when the robot has a detector (Robot::detector) that can see the target:
  /// the prior P(present), the detector's recall, the "no" threshold, the next look's choice.
  PresenceOptions presence;
  /// std::nullopt when valid, else the field at fault and why.
  Validation validate() const;
};

/// How a run ended.
enum class ExecutorStatus {
  Answered,        ///< the image of v* was taken
  NotAQuestion,    ///< the parser found no single-viewpoint question (see `parse`)
  NothingVisible,  ///< no viewpoint sees the location (or its field is empty)
  Unreachable,     ///< every viewpoint that could see it was unreachable
  TimeBudget,      ///< max_time_s ran out
  DistanceBudget,  ///< max_distance_m ran out
  Cancelled,       ///< the cancel flag was set
  CameraFailed,    ///< the camera threw when the image was taken (message says why)
  /// Look-until-sure stopped undecided: no reachable viewpoint adds mass, or max_looks images
  /// were taken (the verdict is cannot_tell; its reason names the cause).
  Undecided,
  DetectorFailed,  ///< the detector threw (message says why; the verdict is cannot_tell)
};

/// `answered`, `not_a_question`, `nothing_visible`, `unreachable`, `time_budget`,
/// `distance_budget`, `cancelled`, `camera_failed`, `undecided`, `detector_failed`.
std::string to_string(ExecutorStatus status);

/// What happened, as the loop reports it through the event callback.
enum class EventKind {
  Started,           ///< scores computed on the prior; `viewpoint` is the first v*
  GoalSent,          ///< a goal was sent; `viewpoint` is it, `message` why
  BestChanged,       ///< re-estimation found another v* (not yet a goal change: hysteresis)
  NavigationFailed,  ///< the navigator failed (or timed out) on the goal; `message` its reason
  FrameIntegrated,   ///< a depth frame was integrated; `frame` says what it changed
  Arrived,           ///< the navigator reached the goal; settling frames follow
  ImageCaptured,     ///< an image was taken at `viewpoint` (the answer, or one look of look-until-sure)
  /// The detector ran on the image just taken; `message` says what it found and P(present).
  Looked,
  Finished,  ///< the run ended; `message` is the status and its reason
  /// The robot moved this tick (more than ExecutorOptions::moved_m or moved_rad); `pose` is where
  /// it is now. For observers that follow the robot between depth frames (memory::Recorder).
  Moved,
};

/// `started`, `goal_sent`, `best_changed`, `navigation_failed`, `frame_integrated`, `arrived`,
/// `image_captured`, `looked`, `finished`, `moved`.
std::string to_string(EventKind kind);

/// One event of a run.
struct ExecutorEvent {
  EventKind kind = EventKind::Started;
  double time = 0;                                      ///< robot clock seconds since the start of the run
  Pose2D pose;                                          ///< the robot's pose then
  std::optional<visibility::ViewpointScore> viewpoint;  ///< v* or the goal, where it applies
  std::string message;
  const FrameIntegration* frame = nullptr;  ///< FrameIntegrated only (valid during the callback)
};

/// Called from the thread that runs the loop, for every event.
using EventCallback = std::function<void(const ExecutorEvent&)>;

/// One re-estimation of v*: after the start, after every frame that flipped occupancy, after a
/// navigation failure.
struct ReEstimation {
  double time = 0;  ///< robot clock seconds since the start
  Pose2D pose;
  int best_viewpoint_id = -1;  ///< v* (-1: every score is 0)
  double best_score = 0;
  int goal_viewpoint_id = -1;  ///< the goal after this step (-1: none)
  bool goal_changed = false;
  std::string cause;   ///< what triggered it: `start`, `frame` (with the flipped voxels), `navigation failed: ...`
  std::string reason;  ///< why the goal changed or stayed (hysteresis), when it applies
};

/// Wall-clock seconds spent, for the benchmark and the trace.
struct ExecutorTiming {
  double setup_s = 0;      ///< parse, fields, scorer and index
  double integrate_s = 0;  ///< every frame's insert, field and index update
  double score_s = 0;      ///< every re-estimation
  double wall_s = 0;       ///< the whole run
  /// Loading what the run works on before it started (scene, truth), when the caller knows it
  /// (session::Session does); 0 otherwise.
  double load_s = 0;
  std::size_t frames = 0;  ///< depth frames integrated
  /// Depth frames polled but not integrated: older than ExecutorOptions::max_frame_lag_s with a
  /// newer frame behind them (the loop's back-pressure).
  std::size_t frames_dropped = 0;
  double max_frame_lag_s = 0;  ///< the largest lag (robot clock − stamp, seconds) of a frame integrated
};

/// The outcome of a run.
struct ExecutorResult {
  ExecutorStatus status = ExecutorStatus::Cancelled;
  std::string message;  ///< why, for people
  std::string question;
  std::optional<language::ParseResult> parse;           ///< when a question was asked
  std::vector<language::ScoredDescriptor> descriptors;  ///< P(z | q) scored
  /// The answer (Answered only): the image of v*, or with a verdict the decisive evidence image.
  std::optional<CameraImage> image;
  /// The last v* (the answer's viewpoint when answered: with a verdict, the decisive image's).
  std::optional<visibility::ViewpointScore> final_viewpoint;
  /// Look-until-sure's verdict, P(present) and evidence (Verdict::NotChecked without a detector
  /// that sees the target).
  VerdictReport verdict;
  visibility::ScoreResult final_scores;  ///< every viewpoint's final score
  std::vector<Pose2D> path;              ///< the robot's poses, one per tick it moved
  double distance_m = 0;                 ///< metres driven
  double sim_time_s = 0;                 ///< robot clock seconds from start to end
  std::vector<ReEstimation> steps;       ///< every re-estimation
  int goal_changes = 0;                  ///< goals sent after the first
  std::vector<int> unreachable_places;   ///< places navigation could not reach
  /// Voxels whose occupancy in the final M3D differs from the start M3D (what the robot
  /// discovered: closed doors, objects the prior did not know, absent ones), voxel centres.
  std::vector<Eigen::Vector3d> discovered;
  ExecutorTiming timing;
  /// With a verdict (look-until-sure ran): the run as the paper's single-view loop ends it, at the
  /// first image of v* — status answered, that image and viewpoint, the path, steps, time and
  /// timing up to then, Verdict::NotChecked — since a run with a detector is the run without one
  /// up to its first image. Null otherwise, or when no image was taken.
  std::shared_ptr<const ExecutorResult> single_view;
  /// An image answers the question: the paper's image of v*, or a verdict of yes or no.
  bool answered() const noexcept { return status == ExecutorStatus::Answered; }
};

/// Runs questions on one robot. Holds the robot's M3D (starting from the scene's), which every
/// run updates and keeps for the next one.
class Executor {
public:
  /// `scene` must outlive the executor. Throws InvalidArgument for invalid options.
  explicit Executor(const base::Scene& scene, ExecutorOptions options = {});
  ~Executor();
  Executor(Executor&&) noexcept;
  Executor& operator=(Executor&&) noexcept;

  /// Answers one question (or descriptor) by driving `robot`. With a detector that sees the
  /// target (Robot::detector), it looks until sure: after each image the detector runs; a
  /// detection is "yes" (re-framed so that it lies inside the image), else the presence posterior
  /// is updated and the robot drives to the viewpoint that rules out the most remaining mass per
  /// second, until P(present) <= presence.no_threshold ("no") or no viewpoint adds mass ("cannot
  /// tell"). A question arrives parsed
  /// (base::parse_query, with its asker): the loop uses that parse and never parses the text.
  /// Events go to `on_event`; a set `cancel` flag ends the run (status Cancelled, the goal
  /// cancelled) within one tick. Throws only for misuse (an empty query, a question not parsed:
  /// InvalidArgument naming `Query::parse`) and for the robot's interfaces' own errors other than
  /// the camera's; every other outcome is a status.
  ExecutorResult run(const base::Query& query, Robot robot, const EventCallback& on_event = {},
                     const std::atomic<bool>* cancel = nullptr);

  /// The robot's current M3D.
  const world::VoxelMap& voxels() const noexcept;
  const ExecutorOptions& options() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qaview::execution

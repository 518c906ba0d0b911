#include "execution/detail/run.hpp"

#include <algorithm>
#include <cmath>

#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"

namespace qaview::execution::detail {

namespace {

Pose2D goal_pose(const visibility::ViewpointScore& v) {
  return {v.x, v.y, v.theta};
}

std::optional<double> score_of(const visibility::ScoreResult& r, int viewpoint_id) {
  for (const auto& v : r.ranked)
    if (v.viewpoint_id == viewpoint_id) return v.reachable ? v.score : 0.0;
  return std::nullopt;
}

/// "0.25 s".
std::string seconds(double s) {
  return significant(s, 3) + " s";
}

std::string percent(double x) {
  return significant(100 * x, 3) + " %";
}

}  // namespace

Run::Run(const base::Scene& scene, world::VoxelMap& m3d, const ExecutorOptions& options, const base::Query& query,
         Robot robot, const EventCallback& on_event, const std::atomic<bool>* cancel,
         const std::vector<float>* clearance_m)
    : scene_(scene),
      m3d_(m3d),
      o_(options),
      query_(query),
      robot_(robot),
      on_event_(on_event),
      cancel_(cancel),
      clearance_m_(clearance_m),
      t0_(robot.clock.now()),
      pose_(robot.navigator.pose()) {
  r_.question = query.question;
}

ExecutorResult Run::execute() {
  if (!start()) return std::move(r_);
  while (!ended()) {
    if (cancelled()) break;
    wait_for_tick();
    follow_pose();
    std::string cause = integrate_frames();
    bool goal_failed = false;
    if (const auto failure = follow_navigation()) {
      goal_failed = true;
      cause = "navigation failed: " + *failure;
    }
    if (!cause.empty() && !(aim_ == Aim::Answer ? re_estimate(cause, goal_failed) : re_plan(cause, goal_failed))) break;
    if (settled()) {
      capture();
      if (ended()) break;
    }
    if (out_of_time() || out_of_distance()) break;
  }
  return std::move(r_);
}

// --- phases -----------------------------------------------------------------------------------

/// The query's descriptors, the live scorer on the robot's M3D, the first v* and goal. False
/// when the run ended there (not a question, nothing to see).
bool Run::start() {
  const Stopwatch setup;
  r_.parse = query_.parse;
  r_.descriptors = base::query_descriptors(query_);
  if (r_.parse && !r_.parse->valid) {
    r_.timing.setup_s = setup.seconds();
    finish(ExecutorStatus::NotAQuestion, std::string(language::to_string(r_.parse->verdict)) + ": " + r_.parse->reason);
    return false;
  }
  live_.emplace(scene_, m3d_, r_.descriptors, o_.live);
  looking_ = start_looking();
  r_.timing.setup_s = setup.seconds();
  const Stopwatch lap;
  r_.final_scores = live_->scores();
  r_.timing.score_s += lap.seconds();
  const auto& best = r_.final_scores.best;
  r_.final_viewpoint = best;
  r_.path.push_back(pose_);
  r_.steps.push_back({elapsed(), pose_, best ? best->viewpoint_id : -1, best ? best->score : 0.0,
                      best ? best->viewpoint_id : -1, best.has_value(), "start", "v* on the starting M3D"});
  emit(EventKind::Started, r_.final_scores.message, best);
  if (!best) {
    nothing_to_see();
    return false;
  }
  goal_ = *best;
  goal_id_ = robot_.navigator.send_goal(goal_pose(goal_));
  emit(EventKind::GoalSent, "first goal: v* on the starting M3D", goal_);
  progress_pose_ = pose_;
  progress_time_ = elapsed();
  next_tick_ = robot_.clock.now();
  return true;
}

/// Sleeps on the robot's clock until the next tick (a simulated clock advances the world). A
/// tick that overran is not made up for: the next one is a period later, or now.
void Run::wait_for_tick() {
  next_tick_ = std::max(next_tick_ + o_.tick_s, robot_.clock.now());
  robot_.clock.sleep_until(next_tick_);
}

/// Reads the pose: the distance driven, the path and EventKind::Moved (a move beyond moved_m /
/// moved_rad), and the last progress toward the goal (beyond progress_m / progress_rad).
void Run::follow_pose() {
  const Pose2D now = robot_.navigator.pose();
  const double moved = std::hypot(now.x - pose_.x, now.y - pose_.y);
  r_.distance_m += moved;
  const bool turned_or_moved = moved > o_.moved_m || std::abs(now.theta - pose_.theta) > o_.moved_rad;
  if (turned_or_moved) r_.path.push_back(now);
  pose_ = now;
  if (turned_or_moved) emit(EventKind::Moved, {}, {});
  if (std::hypot(pose_.x - progress_pose_.x, pose_.y - progress_pose_.y) > o_.progress_m ||
      std::abs(pose_.theta - progress_pose_.theta) > o_.progress_rad) {
    progress_pose_ = pose_;
    progress_time_ = elapsed();
  }
}

/// Integrates the depth frames that arrived into M3D (and the fields and index), oldest first:
/// polled once, then each integrated unless it is older than max_frame_lag_s and a newer one
/// waits (dropped, counted); frames at the goal count toward settling. The re-estimation's
/// cause when occupancy flipped, else "".
std::string Run::integrate_frames() {
  std::vector<DepthFrame> backlog;
  while (auto frame = robot_.depth.poll()) backlog.push_back(std::move(*frame));
  std::size_t flips = 0, dropped = 0;
  for (std::size_t i = 0; i < backlog.size(); ++i) {
    const double lag = robot_.clock.now() - backlog[i].stamp;
    if (i + 1 < backlog.size() && lag > o_.max_frame_lag_s) {
      ++dropped;
      ++r_.timing.frames_dropped;
      continue;
    }
    const FrameIntegration fi = live_->integrate(backlog[i]);
    ++r_.timing.frames;
    r_.timing.integrate_s += fi.total_s;
    r_.timing.max_frame_lag_s = std::max(r_.timing.max_frame_lag_s, lag);
    for (const auto& k : fi.flipped_keys)
      start_occupied_.try_emplace(world::detail::pack_key(k), m3d_.key_state(k) != world::VoxelState::Occupied);
    flips += fi.voxels_flipped;
    if (arrived_) ++settled_;
    std::string message = std::to_string(fi.voxels_flipped) + " voxels flipped";
    if (dropped > 0)
      message += "; " + std::to_string(dropped) + (dropped == 1 ? " older frame" : " older frames") +
                 " dropped (lag > " + seconds(o_.max_frame_lag_s) + ")";
    dropped = 0;
    emit(EventKind::FrameIntegrated, message, {}, &fi);
  }
  return flips > 0 ? "frame: " + std::to_string(flips) + " voxels flipped" : std::string{};
}

/// The navigator's word on the goal: a failure (failed, cancelled on its own, or no progress
/// for navigation_timeout_s) marks the goal's place unreachable and is returned; a goal reached
/// starts settling.
std::optional<std::string> Run::follow_navigation() {
  const NavigationState nav = robot_.navigator.state();
  if (nav.goal_id != goal_id_) return std::nullopt;
  std::string failure;
  if (nav.status == NavigationStatus::Failed) failure = nav.reason.empty() ? "navigation failed" : nav.reason;
  if (nav.status == NavigationStatus::Cancelled) failure = "the navigator cancelled the goal";
  if (nav.status == NavigationStatus::Active && elapsed() - progress_time_ > o_.navigation_timeout_s) {
    robot_.navigator.cancel();
    failure = "no progress for " + std::to_string(static_cast<int>(o_.navigation_timeout_s)) + " s";
  }
  if (!failure.empty()) {
    if (aim_ != Aim::Reframe) {  // a re-framing turn is not a viewpoint of the map
      live_->mark_place_unreachable(goal_.place_id);
      r_.unreachable_places.push_back(goal_.place_id);
    }
    failures_.push_back(failure);
    emit(EventKind::NavigationFailed, failure, goal_);
    arrived_ = false;
    return failure;
  }
  if (nav.status == NavigationStatus::Reached && !arrived_) {
    arrived_ = true;
    settled_ = 0;
    emit(EventKind::Arrived, "reached viewpoint " + std::to_string(goal_.viewpoint_id), goal_);
  }
  return std::nullopt;
}

/// Re-estimates v* on the updated M3D and reachability, and changes the goal when change_goal()
/// says why. False when the run ended (no viewpoint sees the location any more).
bool Run::re_estimate(const std::string& cause, bool goal_failed) {
  const Stopwatch lap;
  r_.final_scores = live_->scores();
  r_.timing.score_s += lap.seconds();
  const auto& best = r_.final_scores.best;
  r_.final_viewpoint = best;
  ReEstimation step{
      elapsed(), pose_, best ? best->viewpoint_id : -1, best ? best->score : 0.0, goal_.viewpoint_id, false, cause, {}};
  if (!best) {
    r_.steps.push_back(step);
    robot_.navigator.cancel();
    nothing_to_see();
    return false;
  }
  if (best->viewpoint_id == goal_.viewpoint_id) {
    goal_ = *best;
    step.reason = "v* unchanged";
    r_.steps.push_back(step);
    return true;
  }
  const double goal_score = score_of(r_.final_scores, goal_.viewpoint_id).value_or(0.0);
  if (const std::string why = change_goal(*best, goal_score, goal_failed); !why.empty()) {
    send_goal(*best, why);
    ++r_.goal_changes;
    step.goal_viewpoint_id = goal_.viewpoint_id;
    step.goal_changed = true;
    step.reason = why;
  } else {
    step.reason = "kept the goal: v* " + std::to_string(best->viewpoint_id) + " is within the hysteresis (" +
                  percent(goal_score > 0 ? best->score / goal_score - 1 : 0) + ")";
    emit(EventKind::BestChanged, step.reason, best);
  }
  r_.steps.push_back(step);
  return true;
}

/// Why the goal (now scoring `goal_score`) gives way to a new v* `best`: it failed, it no
/// longer sees the location, or `best` beats it by more than the hysteresis; "" keeps the goal.
std::string Run::change_goal(const visibility::ViewpointScore& best, double goal_score, bool goal_failed) const {
  if (goal_failed) return "the goal was unreachable";
  if (goal_score <= 0) return "the goal no longer sees the location";
  if (best.score > goal_score * (1 + o_.hysteresis))
    return "viewpoint " + std::to_string(best.viewpoint_id) + " beats the goal by " +
           percent(best.score / goal_score - 1);
  return {};
}

/// Makes `goal` the goal and sends it (settling starts again on arrival).
void Run::send_goal(const visibility::ViewpointScore& goal, const std::string& why) {
  goal_ = goal;
  goal_id_ = robot_.navigator.send_goal(goal_pose(goal_));
  arrived_ = false;
  settled_ = 0;
  emit(EventKind::GoalSent, why, goal_);
}

/// Takes an image at the goal: without a detector that sees the target it is the answer and
/// ends the run (answered, or camera_failed); with one, look() decides what it shows.
void Run::capture() {
  if (aim_ != Aim::Reframe) r_.final_viewpoint = goal_;
  CameraImage image;
  try {
    image = robot_.camera.capture();
  } catch (const Error& e) {
    finish(ExecutorStatus::CameraFailed, e.what());
    return;
  }
  emit(EventKind::ImageCaptured, "image taken at viewpoint " + std::to_string(goal_.viewpoint_id), goal_);
  const std::string answered =
      "image of viewpoint " + std::to_string(goal_.viewpoint_id) + " (score " + std::to_string(goal_.score) + ")";
  if (looking_) {
    if (r_.verdict.evidence.empty()) {  // the paper's loop would end here
      auto single = std::make_shared<ExecutorResult>(r_);
      single->image = image;
      single->status = ExecutorStatus::Answered;
      single->message = answered;
      single->verdict = {};
      single->verdict.reason = "the single-view answer: the image of v*";
      single->discovered = discovered();
      single->sim_time_s = elapsed();
      single->timing.wall_s = wall_.seconds();
      r_.single_view = std::move(single);
    }
    look(std::move(image));
    return;
  }
  r_.image = std::move(image);
  finish(ExecutorStatus::Answered, answered);
}

// --- stop rules -------------------------------------------------------------------------------

/// The cancel flag is set: the goal is cancelled, the run ends `cancelled`.
bool Run::cancelled() {
  if (!cancel_ || !cancel_->load()) return false;
  robot_.navigator.cancel();
  finish(ExecutorStatus::Cancelled, "cancelled");
  return true;
}

/// max_time_s of the robot's clock ran out.
bool Run::out_of_time() {
  if (!(elapsed() > o_.max_time_s)) return false;
  robot_.navigator.cancel();
  finish(ExecutorStatus::TimeBudget, "no answer within " + std::to_string(o_.max_time_s) + " s");
  return true;
}

/// max_distance_m driven.
bool Run::out_of_distance() {
  if (!(r_.distance_m > o_.max_distance_m)) return false;
  robot_.navigator.cancel();
  finish(ExecutorStatus::DistanceBudget, "no answer within " + std::to_string(o_.max_distance_m) + " m");
  return true;
}

/// No viewpoint the robot may drive to sees the location: `unreachable` when places failed on
/// the way, else `nothing_visible`.
void Run::nothing_to_see() {
  if (!r_.unreachable_places.empty()) {
    finish(ExecutorStatus::Unreachable, "every viewpoint that could see the location is unreachable (" +
                                            std::to_string(r_.unreachable_places.size()) + " places failed)");
    return;
  }
  const bool empty = r_.final_scores.status == visibility::ScoreStatus::EmptyField;
  finish(ExecutorStatus::NothingVisible, empty ? "the location has no occupied voxel to look at"
                                               : "no viewpoint the robot may drive to sees the location");
}

// --- bookkeeping ------------------------------------------------------------------------------

/// Ends the run: the status, its reason, the verdict when none was reached, what the robot
/// discovered, the times, and the Finished event.
std::vector<Eigen::Vector3d> Run::discovered() const {
  std::vector<Eigen::Vector3d> out;
  for (const auto& [packed, was] : start_occupied_) {
    const octomap::OcTreeKey k = world::detail::unpack_key(packed);
    if ((m3d_.key_state(k) == world::VoxelState::Occupied) != was) out.push_back(m3d_.center(k));
  }
  return out;
}

void Run::finish(ExecutorStatus status, std::string message) {
  r_.discovered = discovered();
  r_.status = status;
  r_.message = std::move(message);
  settle_verdict();
  r_.sim_time_s = elapsed();
  r_.timing.wall_s = wall_.seconds();
  emit(EventKind::Finished, to_string(status) + ": " + r_.message, r_.final_viewpoint);
  ended_ = true;
}

void Run::emit(EventKind kind, std::string message, std::optional<visibility::ViewpointScore> v,
               const FrameIntegration* frame) const {
  if (!on_event_) return;
  ExecutorEvent e;
  e.kind = kind;
  e.time = elapsed();
  e.pose = pose_;
  e.viewpoint = std::move(v);
  e.message = std::move(message);
  e.frame = frame;
  on_event_(e);
}

}  // namespace qaview::execution::detail

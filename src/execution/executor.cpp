#include "qaview/execution/executor.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"

namespace qaview::execution {

Validation ExecutorOptions::validate() const {
  if (auto why = nested("live", live.validate())) return why;
  if (!(hysteresis >= 0 && hysteresis <= 10)) return invalid("hysteresis", "must be in [0, 10] (a fraction)");
  if (!(std::isfinite(tick_s) && tick_s > 0 && tick_s <= 10)) return invalid("tick_s", "must be in (0, 10] seconds");
  if (settle_frames < 0 || settle_frames > 1000) return invalid("settle_frames", "must be in [0, 1000]");
  if (!(std::isfinite(max_time_s) && max_time_s > 0)) return invalid("max_time_s", "must be finite and > 0 seconds");
  if (!(std::isfinite(max_distance_m) && max_distance_m > 0))
    return invalid("max_distance_m", "must be finite and > 0 metres");
  if (!(std::isfinite(navigation_timeout_s) && navigation_timeout_s > 0))
    return invalid("navigation_timeout_s", "must be finite and > 0 seconds");
  return std::nullopt;
}

std::string to_string(ExecutorStatus status) {
  switch (status) {
    case ExecutorStatus::Answered:
      return "answered";
    case ExecutorStatus::NotAQuestion:
      return "not_a_question";
    case ExecutorStatus::NothingVisible:
      return "nothing_visible";
    case ExecutorStatus::Unreachable:
      return "unreachable";
    case ExecutorStatus::TimeBudget:
      return "time_budget";
    case ExecutorStatus::DistanceBudget:
      return "distance_budget";
    case ExecutorStatus::Cancelled:
      return "cancelled";
    case ExecutorStatus::CameraFailed:
      return "camera_failed";
  }
  return "unknown";
}

std::string to_string(EventKind kind) {
  switch (kind) {
    case EventKind::Started:
      return "started";
    case EventKind::GoalSent:
      return "goal_sent";
    case EventKind::BestChanged:
      return "best_changed";
    case EventKind::NavigationFailed:
      return "navigation_failed";
    case EventKind::FrameIntegrated:
      return "frame_integrated";
    case EventKind::Arrived:
      return "arrived";
    case EventKind::ImageCaptured:
      return "image_captured";
    case EventKind::Finished:
      return "finished";
    case EventKind::Moved:
      return "moved";
  }
  return "unknown";
}

struct Executor::Impl {
  const pipeline::Scene* scene;
  ExecutorOptions options;
  world::VoxelMap m3d;
};

Executor::Executor(const pipeline::Scene& scene, ExecutorOptions options) : impl_(std::make_unique<Impl>()) {
  throw_if_invalid(options.validate(), "ExecutorOptions");
  impl_->scene = &scene;
  impl_->options = std::move(options);
  impl_->m3d = world::VoxelMap(std::make_unique<octomap::OcTree>(scene.voxels.octree()));
}

Executor::~Executor() = default;
Executor::Executor(Executor&&) noexcept = default;
Executor& Executor::operator=(Executor&&) noexcept = default;

const world::VoxelMap& Executor::voxels() const noexcept {
  return impl_->m3d;
}
const ExecutorOptions& Executor::options() const noexcept {
  return impl_->options;
}

namespace {

Pose2D goal_pose(const visibility::ViewpointScore& v) {
  return {v.x, v.y, v.theta};
}

std::optional<double> score_of(const visibility::ScoreResult& r, int viewpoint_id) {
  for (const auto& v : r.ranked)
    if (v.viewpoint_id == viewpoint_id) return v.reachable ? v.score : 0.0;
  return std::nullopt;
}

std::string percent(double x) {
  std::ostringstream s;
  s.precision(3);
  s << 100 * x << " %";
  return s.str();
}

std::uint64_t pack(const octomap::OcTreeKey& k) {
  return (std::uint64_t{k[0]} << 32) | (std::uint64_t{k[1]} << 16) | k[2];
}

}  // namespace

ExecutorResult Executor::run(const pipeline::Query& query, Robot robot, const EventCallback& on_event,
                             const std::atomic<bool>* cancel) {
  Impl& m = *impl_;
  const ExecutorOptions& o = m.options;
  const Stopwatch wall;
  ExecutorResult r;
  r.question = query.question;
  const double t0 = robot.clock.now();
  const auto elapsed = [&] { return robot.clock.now() - t0; };
  Pose2D pose = robot.navigator.pose();
  const auto emit = [&](EventKind kind, std::string message, std::optional<visibility::ViewpointScore> v = {},
                        const FrameIntegration* frame = nullptr) {
    if (!on_event) return;
    ExecutorEvent e;
    e.kind = kind;
    e.time = elapsed();
    e.pose = pose;
    e.viewpoint = std::move(v);
    e.message = std::move(message);
    e.frame = frame;
    on_event(e);
  };
  std::unordered_map<std::uint64_t, bool> start_occupied;  // voxels that flipped: occupied at the start?
  const auto finish = [&](ExecutorStatus status, std::string message) {
    for (const auto& [packed, was] : start_occupied) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(packed >> 32),
                                 static_cast<octomap::key_type>((packed >> 16) & 0xffff),
                                 static_cast<octomap::key_type>(packed & 0xffff));
      if ((m.m3d.key_state(k) == world::VoxelState::Occupied) != was) r.discovered.push_back(m.m3d.center(k));
    }
    r.status = status;
    r.message = std::move(message);
    r.sim_time_s = elapsed();
    r.timing.wall_s = wall.seconds();
    emit(EventKind::Finished, to_string(status) + ": " + r.message, r.final_viewpoint);
    return r;
  };

  // The question's descriptors, and the scores on the robot's current M3D.
  const Stopwatch setup;
  r.descriptors = pipeline::query_descriptors(*m.scene, query, o.parser, &r.parse);
  if (r.parse && !r.parse->valid) {
    r.timing.setup_s = setup.seconds();
    return finish(ExecutorStatus::NotAQuestion,
                  std::string(language::to_string(r.parse->verdict)) + ": " + r.parse->reason);
  }
  LiveScorer live(*m.scene, m.m3d, r.descriptors, o.live);
  r.timing.setup_s = setup.seconds();
  Stopwatch lap;
  r.final_scores = live.scores();
  r.timing.score_s += lap.seconds();
  std::optional<visibility::ViewpointScore> best = r.final_scores.best;
  r.final_viewpoint = best;
  r.path.push_back(pose);
  r.steps.push_back({elapsed(), pose, best ? best->viewpoint_id : -1, best ? best->score : 0.0,
                     best ? best->viewpoint_id : -1, best.has_value(), "start", "v* on the starting M3D"});
  emit(EventKind::Started, r.final_scores.message, best);
  const auto nothing_to_see = [&] {
    const bool empty = r.final_scores.status == visibility::ScoreStatus::EmptyField;
    if (!r.unreachable_places.empty())
      return finish(ExecutorStatus::Unreachable, "every viewpoint that could see the location is unreachable (" +
                                                     std::to_string(r.unreachable_places.size()) + " places failed)");
    return finish(ExecutorStatus::NothingVisible, empty ? "the location has no occupied voxel to look at"
                                                        : "no viewpoint the robot may drive to sees the location");
  };
  if (!best) return nothing_to_see();

  visibility::ViewpointScore goal = *best;
  std::uint64_t goal_id = robot.navigator.send_goal(goal_pose(goal));
  emit(EventKind::GoalSent, "first goal: v* on the starting M3D", goal);

  bool arrived = false;
  int settled = 0;
  Pose2D progress_pose = pose;
  double progress_time = elapsed();
  double next_tick = robot.clock.now();
  while (true) {
    if (cancel && cancel->load()) {
      robot.navigator.cancel();
      return finish(ExecutorStatus::Cancelled, "cancelled");
    }
    next_tick += o.tick_s;
    robot.clock.sleep_until(next_tick);
    const Pose2D now_pose = robot.navigator.pose();
    const double moved = std::hypot(now_pose.x - pose.x, now_pose.y - pose.y);
    r.distance_m += moved;
    const bool turned_or_moved = moved > 0.01 || std::abs(now_pose.theta - pose.theta) > 0.01;
    if (turned_or_moved) r.path.push_back(now_pose);
    pose = now_pose;
    if (turned_or_moved) emit(EventKind::Moved, {}, {});
    if (std::hypot(pose.x - progress_pose.x, pose.y - progress_pose.y) > 0.05 ||
        std::abs(pose.theta - progress_pose.theta) > 0.05) {
      progress_pose = pose;
      progress_time = elapsed();
    }

    // Depth frames into M3D.
    std::string cause;
    std::size_t flips = 0;
    while (auto frame = robot.depth.poll()) {
      const FrameIntegration fi = live.integrate(*frame);
      ++r.timing.frames;
      r.timing.integrate_s += fi.total_s;
      for (const auto& k : fi.flipped_keys)
        start_occupied.try_emplace(pack(k), m.m3d.key_state(k) != world::VoxelState::Occupied);
      flips += fi.voxels_flipped;
      if (arrived) ++settled;
      emit(EventKind::FrameIntegrated, std::to_string(fi.voxels_flipped) + " voxels flipped", {}, &fi);
    }
    if (flips > 0) cause = "frame: " + std::to_string(flips) + " voxels flipped";

    // Navigation.
    bool goal_failed = false;
    const NavigationState nav = robot.navigator.state();
    if (nav.goal_id == goal_id) {
      std::string failure;
      if (nav.status == NavigationStatus::Failed) failure = nav.reason.empty() ? "navigation failed" : nav.reason;
      if (nav.status == NavigationStatus::Cancelled) failure = "the navigator cancelled the goal";
      if (nav.status == NavigationStatus::Active && elapsed() - progress_time > o.navigation_timeout_s) {
        robot.navigator.cancel();
        failure = "no progress for " + std::to_string(static_cast<int>(o.navigation_timeout_s)) + " s";
      }
      if (!failure.empty()) {
        goal_failed = true;
        live.mark_place_unreachable(goal.place_id);
        r.unreachable_places.push_back(goal.place_id);
        emit(EventKind::NavigationFailed, failure, goal);
        cause = "navigation failed: " + failure;
        arrived = false;
      } else if (nav.status == NavigationStatus::Reached && !arrived) {
        arrived = true;
        settled = 0;
        emit(EventKind::Arrived, "reached viewpoint " + std::to_string(goal.viewpoint_id), goal);
      }
    }

    // Re-estimate v* when the map or the reachability changed.
    if (!cause.empty()) {
      lap.restart();
      r.final_scores = live.scores();
      r.timing.score_s += lap.seconds();
      best = r.final_scores.best;
      r.final_viewpoint = best;
      ReEstimation step{
          elapsed(), pose, best ? best->viewpoint_id : -1, best ? best->score : 0.0, goal.viewpoint_id, false,
          cause,     {}};
      if (!best) {
        r.steps.push_back(step);
        robot.navigator.cancel();
        return nothing_to_see();
      }
      const double goal_score = score_of(r.final_scores, goal.viewpoint_id).value_or(0.0);
      if (best->viewpoint_id != goal.viewpoint_id) {
        std::string why;
        if (goal_failed)
          why = "the goal was unreachable";
        else if (goal_score <= 0)
          why = "the goal no longer sees the location";
        else if (best->score > goal_score * (1 + o.hysteresis))
          why = "viewpoint " + std::to_string(best->viewpoint_id) + " beats the goal by " +
                percent(best->score / goal_score - 1);
        if (!why.empty()) {
          goal = *best;
          goal_id = robot.navigator.send_goal(goal_pose(goal));
          ++r.goal_changes;
          arrived = false;
          settled = 0;
          step.goal_viewpoint_id = goal.viewpoint_id;
          step.goal_changed = true;
          step.reason = why;
          emit(EventKind::GoalSent, why, goal);
        } else {
          step.reason = "kept the goal: v* " + std::to_string(best->viewpoint_id) + " is within the hysteresis (" +
                        percent(goal_score > 0 ? best->score / goal_score - 1 : 0) + ")";
          emit(EventKind::BestChanged, step.reason, best);
        }
      } else {
        goal = *best;
        step.reason = "v* unchanged";
      }
      r.steps.push_back(step);
    }

    // On arrival, once v* held over the settling frames: the answer.
    if (arrived && settled >= o.settle_frames) {
      r.final_viewpoint = goal;
      try {
        r.image = robot.camera.capture();
      } catch (const Error& e) {
        return finish(ExecutorStatus::CameraFailed, e.what());
      }
      emit(EventKind::ImageCaptured, "image taken at viewpoint " + std::to_string(goal.viewpoint_id), goal);
      break;
    }
    if (elapsed() > o.max_time_s) {
      robot.navigator.cancel();
      return finish(ExecutorStatus::TimeBudget, "no answer within " + std::to_string(o.max_time_s) + " s");
    }
    if (r.distance_m > o.max_distance_m) {
      robot.navigator.cancel();
      return finish(ExecutorStatus::DistanceBudget, "no answer within " + std::to_string(o.max_distance_m) + " m");
    }
  }
  return finish(ExecutorStatus::Answered, "image of viewpoint " + std::to_string(goal.viewpoint_id) + " (score " +
                                              std::to_string(goal.score) + ")");
}

}  // namespace qaview::execution

#include "qaview/execution/executor.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "execution/detail/run.hpp"
#include "qaview/core/error.hpp"
#include "qaview/topology/distance_fields.hpp"

namespace qaview::execution {

Validation ExecutorOptions::validate() const {
  if (auto why = nested("live", live.validate())) return why;
  if (auto why = nested("presence", presence.validate())) return why;
  if (!(hysteresis >= 0 && hysteresis <= 10)) return invalid("hysteresis", "must be in [0, 10] (a fraction)");
  if (!(std::isfinite(tick_s) && tick_s > 0 && tick_s <= 10)) return invalid("tick_s", "must be in (0, 10] seconds");
  if (!(std::isfinite(max_frame_lag_s) && max_frame_lag_s > 0))
    return invalid("max_frame_lag_s", "must be finite and > 0 seconds");
  if (settle_frames < 0 || settle_frames > 1000) return invalid("settle_frames", "must be in [0, 1000]");
  if (!(std::isfinite(max_time_s) && max_time_s > 0)) return invalid("max_time_s", "must be finite and > 0 seconds");
  if (!(std::isfinite(max_distance_m) && max_distance_m > 0))
    return invalid("max_distance_m", "must be finite and > 0 metres");
  if (!(std::isfinite(navigation_timeout_s) && navigation_timeout_s > 0))
    return invalid("navigation_timeout_s", "must be finite and > 0 seconds");
  if (!(progress_m > 0 && progress_m <= 10)) return invalid("progress_m", "must be in (0, 10] metres");
  if (!(progress_rad > 0 && progress_rad <= 10)) return invalid("progress_rad", "must be in (0, 10] radians");
  if (!(moved_m >= 0 && moved_m <= 10)) return invalid("moved_m", "must be in [0, 10] metres");
  if (!(moved_rad >= 0 && moved_rad <= 10)) return invalid("moved_rad", "must be in [0, 10] radians");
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
    case ExecutorStatus::Undecided:
      return "undecided";
    case ExecutorStatus::DetectorFailed:
      return "detector_failed";
  }
  return "unknown";
}

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::NotChecked:
      return "not_checked";
    case Verdict::Yes:
      return "yes";
    case Verdict::No:
      return "no";
    case Verdict::CannotTell:
      return "cannot_tell";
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
    case EventKind::Looked:
      return "looked";
    case EventKind::Finished:
      return "finished";
    case EventKind::Moved:
      return "moved";
  }
  return "unknown";
}

struct Executor::Impl {
  const base::Scene* scene;
  ExecutorOptions options;
  world::VoxelMap m3d;
  std::vector<float> clearance_m;  // M2D's obstacle distance per cell (computed on first use)
};

Executor::Executor(const base::Scene& scene, ExecutorOptions options) : impl_(std::make_unique<Impl>()) {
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

ExecutorResult Executor::run(const base::Query& query, Robot robot, const EventCallback& on_event,
                             const std::atomic<bool>* cancel) {
  Impl& m = *impl_;
  // M2D's clearance, for look-until-sure's travel estimates: once per executor.
  if (robot.detector && m.clearance_m.empty()) m.clearance_m = topology::obstacle_distance_field(m.scene->map);
  return detail::Run(*m.scene, m.m3d, m.options, query, robot, on_event, cancel,
                     m.clearance_m.empty() ? nullptr : &m.clearance_m)
      .execute();
}

}  // namespace qaview::execution

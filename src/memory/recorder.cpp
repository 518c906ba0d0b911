#include "qaview/memory/recorder.hpp"

#include <cmath>
#include <map>

#include "qaview/core/angles.hpp"
#include "qaview/core/stopwatch.hpp"

namespace qaview::memory {

Validation RecorderOptions::validate() const {
  if (!(position_tolerance_m > 0)) return invalid("position_tolerance_m", "must be > 0 metres");
  if (!(yaw_tolerance_deg > 0 && yaw_tolerance_deg <= 180)) return invalid("yaw_tolerance_deg", "must be in (0, 180]");
  if (!(leave_factor >= 1)) return invalid("leave_factor", "must be >= 1");
  if (!(track_step_m > 0)) return invalid("track_step_m", "must be > 0 metres");
  if (!(track_turn_deg > 0)) return invalid("track_turn_deg", "must be > 0 degrees");
  return std::nullopt;
}

Recorder::Recorder(ImageMemory& memory, std::vector<topology::Viewpoint> viewpoints, execution::Camera& camera,
                   RecorderOptions options, TimeMapping time)
    : memory_(memory),
      viewpoints_(std::move(viewpoints)),
      inside_(viewpoints_.size(), 0),
      camera_(camera),
      options_(std::move(options)),
      time_(std::move(time)) {
  throw_if_invalid(options_.validate(), "RecorderOptions");
  if (!memory_.writable()) throw InvalidArgument("memory", memory_.path().string() + " is open read-only");
  if (!time_) time_ = [](double) { return unix_now(); };
  m3d_version_ = memory_.m3d_version();
}

Observation observation_at(const topology::Viewpoint& v, const execution::Pose2D& pose) {
  Observation o;
  o.viewpoint_id = v.id;
  o.place_id = v.place_id;
  o.viewpoint_x = v.x;
  o.viewpoint_y = v.y;
  o.viewpoint_theta = v.theta;
  o.pose = pose;
  return o;
}

Observation Recorder::record(const topology::Viewpoint& v, const execution::CameraImage& image,
                             const execution::Pose2D& pose) {
  Observation o = observation_at(v, pose);
  o.robot_stamp = image.stamp;
  o.time = time_(image.stamp);
  o.m3d_version = m3d_version_;
  o.source = options_.source;
  const Stopwatch watch;
  o = memory_.record(std::move(o), image.image);
  stats_.record_s.push_back(watch.seconds());
  ++stats_.recorded;
  return o;
}

Recorder::~Recorder() {
  flush_track();
}

void Recorder::flush_track() {
  if (track_.empty()) return;
  try {
    memory_.add_track(track_);
  } catch (const Error& e) {
    ++stats_.failures;
    stats_.last_error = e.what();
  }
  track_.clear();
}

std::vector<Observation> Recorder::observe(const execution::Pose2D& pose, double stamp) {
  if (options_.track &&
      (!last_track_ || std::hypot(pose.x - last_track_->x, pose.y - last_track_->y) >= options_.track_step_m ||
       std::abs(wrap_pi(pose.theta - last_track_->theta)) >= radians(options_.track_turn_deg))) {
    last_track_ = pose;
    track_.push_back({time_(stamp), pose});
  }
  const double tol = options_.position_tolerance_m, yaw_tol = radians(options_.yaw_tolerance_deg);
  const double leave = options_.leave_factor;
  // The entered viewpoint of each place with the smallest yaw error.
  std::map<int, std::pair<double, std::size_t>> entered;
  for (std::size_t i = 0; i < viewpoints_.size(); ++i) {
    const auto& v = viewpoints_[i];
    const double d = std::hypot(pose.x - v.x, pose.y - v.y);
    if (d > tol * leave) {
      inside_[i] = 0;
      continue;
    }
    const double dyaw = std::abs(wrap_pi(pose.theta - v.theta));
    if (dyaw > yaw_tol * leave) {
      inside_[i] = 0;
      continue;
    }
    if (inside_[i] || d > tol || dyaw > yaw_tol) continue;
    auto [it, fresh] = entered.try_emplace(v.place_id, dyaw, i);
    if (!fresh && dyaw < it->second.first) it->second = {dyaw, i};
  }
  std::vector<Observation> out;
  if (!entered.empty() || track_.size() >= 32) flush_track();  // the path up to the image first
  for (const auto& [place, entry] : entered) {
    const std::size_t i = entry.second;
    inside_[i] = 1;
    ++stats_.visits;
    try {
      const Stopwatch watch;
      const execution::CameraImage image = camera_.capture();
      stats_.capture_s += watch.seconds();
      out.push_back(record(viewpoints_[i], image, pose));
    } catch (const Error& e) {
      ++stats_.failures;
      stats_.last_error = e.what();
    }
  }
  return out;
}

execution::EventCallback Recorder::events(execution::EventCallback next) {
  return [this, next = std::move(next)](const execution::ExecutorEvent& e) {
    observe(e.pose, e.time);
    if (next) next(e);
  };
}

}  // namespace qaview::memory

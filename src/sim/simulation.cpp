#include "qaview/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "sim/detail/pinhole_rays.hpp"

namespace qaview::sim {
namespace {

bool positive(double v) {
  return std::isfinite(v) && v > 0;
}

}  // namespace

SimulationOptions SimulationOptions::from_manifest(const world::WorldManifest& manifest) {
  SimulationOptions o;
  o.robot.radius_m = manifest.robot.radius_m;
  o.rgb = RgbCameraOptions::from_camera(manifest.camera);
  return o;
}

Validation SimulationOptions::validate() const {
  if (auto v = nested("robot", robot.validate())) return v;
  if (auto v = nested("depth", depth.validate())) return v;
  if (auto v = nested("rgb", rgb.validate())) return v;
  if (!positive(depth_rate_hz)) return invalid("depth_rate_hz", "must be finite and > 0");
  if (!positive(time_step_s)) return invalid("time_step_s", "must be finite and > 0 seconds");
  if (max_queued_frames < 1) return invalid("max_queued_frames", "must be >= 1");
  return std::nullopt;
}

struct Simulation::Impl {
  /// The clock: sleeping advances the world.
  class Clock final : public execution::Clock {
  public:
    explicit Clock(Impl& s) : s_(s) {}
    double now() const override { return s_.time; }
    void sleep_until(double t) override { s_.sleep_until(t); }

  private:
    Impl& s_;
  };
  /// The depth sensor: frames queued in simulated time.
  class Depth final : public execution::DepthSensor {
  public:
    explicit Depth(Impl& s) : s_(s) {}
    std::optional<execution::DepthFrame> poll() override {
      if (s_.queue.empty()) return std::nullopt;
      auto f = std::move(s_.queue.front());
      s_.queue.pop_front();
      return f;
    }

  private:
    Impl& s_;
  };
  /// The colour camera.
  class Camera final : public execution::Camera {
  public:
    explicit Camera(Impl& s) : s_(s) {}
    execution::CameraImage capture() override { return s_.capture().camera; }

  private:
    Impl& s_;
  };
  /// The navigator: the robot, or a fault that never reports.
  class Navigator final : public execution::Navigator {
  public:
    explicit Navigator(Impl& s) : s_(s) {}
    std::uint64_t send_goal(const execution::Pose2D& goal) override {
      if (!s_.options.faults.navigation_never_reports) return s_.robot.send_goal(goal);
      hung_ = {execution::NavigationStatus::Active, hung_.goal_id + 1, ""};
      return hung_.goal_id;
    }
    execution::NavigationState state() const override {
      return s_.options.faults.navigation_never_reports ? hung_ : s_.robot.state();
    }
    void cancel() override {
      if (!s_.options.faults.navigation_never_reports) return s_.robot.cancel();
      if (hung_.status == execution::NavigationStatus::Active) hung_.status = execution::NavigationStatus::Cancelled;
    }
    execution::Pose2D pose() const override { return s_.robot.pose(); }

  private:
    Impl& s_;
    execution::NavigationState hung_;
  };

  Impl(const world::OccupancyMap& map, const world::SemanticMap& semantics, std::shared_ptr<const TrueWorld> t,
       execution::Pose2D start, SimulationOptions o)
      : options((throw_if_invalid(o.validate(), "SimulationOptions"), std::move(o))),
        truth(t ? std::move(t) : throw InvalidArgument("truth", "must not be null")),
        depth(*truth, options.depth),
        rgb(*truth, options.rgb),
        robot(map, semantics, *truth, start, options.robot),
        clock(*this),
        depth_sensor(*this),
        camera(*this),
        navigator(*this) {
    const world::Box3& b = truth->bounds();
    const world::BoundingBox grid = map.geometry().bounds();
    const Eigen::Vector2d lo = grid.min, hi = grid.max;
    if (!b.empty() && (b.max.x() < lo.x() || b.min.x() > hi.x() || b.max.y() < lo.y() || b.min.y() > hi.y()))
      throw InvalidArgument("truth", "its voxels do not overlap the map");
    render_due_frames();
  }

  void advance_to(double t) {
    if (!std::isfinite(t)) throw InvalidArgument("t", "must be finite seconds");
    while (time < t) {
      if (!options.faults.navigation_never_reports) robot.step(options.time_step_s);
      ++steps;
      time = static_cast<double>(steps) * options.time_step_s;
      render_due_frames();
    }
  }

  /// The clock's sleep: advance_to(t), in real time first charging the caller's wall time since
  /// the previous sleep returned.
  void sleep_until(double t) {
    if (!std::isfinite(t)) throw InvalidArgument("t", "must be finite seconds");
    if (options.real_time && caller_since) t = std::max(t, time + caller_since->seconds());
    advance_to(t);
    if (options.real_time) caller_since.emplace();
  }

  void render_due_frames() {
    while (static_cast<double>(next_frame) / options.depth_rate_hz <= time + 1e-9) {
      const std::uint64_t n = next_frame++;
      std::optional<std::uint64_t> noise;
      if (options.depth_noise) noise = detail::splitmix64(options.seed ^ detail::splitmix64(n));
      last_depth = depth.render(robot.pose(), time, noise);
      auto frame = depth.to_frame(*last_depth);
      robot.observe(frame);
      if (options.faults.depth_nan_points) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        frame.points.insert(frame.points.end(), 3, Eigen::Vector3f(nan, nan, nan));
      }
      if (options.faults.depth_far_points)
        frame.points.insert(frame.points.end(), 3, Eigen::Vector3f(1e7f, -1e7f, 1.0f));
      queue.push_back(std::move(frame));
      ++rendered;
      while (queue.size() > options.max_queued_frames) {
        queue.pop_front();
        ++dropped;
      }
    }
  }

  RgbFrame capture() {
    if (options.faults.camera_fails) throw Error("simulated camera fault: no image");
    last_capture = rgb.render(robot.pose(), time);
    return *last_capture;
  }

  SimulationOptions options;
  std::shared_ptr<const TrueWorld> truth;
  DepthCamera depth;
  RgbCamera rgb;
  SimRobot robot;
  Clock clock;
  Depth depth_sensor;
  Camera camera;
  Navigator navigator;
  std::uint64_t steps = 0;
  double time = 0;
  std::uint64_t next_frame = 0;
  std::deque<execution::DepthFrame> queue;
  std::size_t rendered = 0, dropped = 0;
  std::optional<Stopwatch> caller_since;  // real_time: since the last sleep_until returned
  std::optional<RgbFrame> last_capture;
  std::optional<DepthImage> last_depth;
};

Simulation::Simulation(const world::OccupancyMap& map, const world::SemanticMap& semantics,
                       std::shared_ptr<const TrueWorld> truth, execution::Pose2D start, SimulationOptions options)
    : impl_(std::make_unique<Impl>(map, semantics, std::move(truth), start, std::move(options))) {}

Simulation::Simulation(const world::World& world, std::shared_ptr<const TrueWorld> truth, execution::Pose2D start,
                       SimulationOptions options)
    : Simulation(world.map, world.semantics, std::move(truth), start, std::move(options)) {}

Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;
Simulation::~Simulation() = default;

execution::Robot Simulation::robot() {
  return {impl_->navigator, impl_->depth_sensor, impl_->camera, impl_->clock};
}
SimRobot& Simulation::navigator() noexcept {
  return impl_->robot;
}
const SimRobot& Simulation::navigator() const noexcept {
  return impl_->robot;
}
execution::Clock& Simulation::clock() noexcept {
  return impl_->clock;
}
execution::DepthSensor& Simulation::depth_sensor() noexcept {
  return impl_->depth_sensor;
}
execution::Camera& Simulation::camera() noexcept {
  return impl_->camera;
}
const TrueWorld& Simulation::truth() const noexcept {
  return *impl_->truth;
}
const DepthCamera& Simulation::depth_camera() const noexcept {
  return impl_->depth;
}
const RgbCamera& Simulation::rgb_camera() const noexcept {
  return impl_->rgb;
}
const SimulationOptions& Simulation::options() const noexcept {
  return impl_->options;
}
double Simulation::now() const noexcept {
  return impl_->time;
}
void Simulation::advance_to(double t) {
  impl_->advance_to(t);
}
RgbFrame Simulation::capture_frame() {
  return impl_->capture();
}
const std::optional<RgbFrame>& Simulation::last_capture() const noexcept {
  return impl_->last_capture;
}
const std::optional<DepthImage>& Simulation::last_depth_image() const noexcept {
  return impl_->last_depth;
}
std::size_t Simulation::frames_rendered() const noexcept {
  return impl_->rendered;
}
std::size_t Simulation::frames_dropped() const noexcept {
  return impl_->dropped;
}

std::unique_ptr<Simulation> first_fitting_simulation(const world::World& world, std::shared_ptr<const TrueWorld> truth,
                                                     std::span<const execution::Pose2D> starts,
                                                     const SimulationOptions& options) {
  for (const auto& start : starts) {
    try {
      return std::make_unique<Simulation>(world, truth, start, options);
    } catch (const InvalidArgument& e) {
      if (e.parameter() != "start") throw;
    }
  }
  return nullptr;
}

}  // namespace qaview::sim

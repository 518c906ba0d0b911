#include "qaview/experiment/nearest.hpp"

#include <algorithm>
#include <cmath>

#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/world/geometry.hpp"

namespace qaview::experiment {

Validation NearestOptions::validate() const {
  if (!(max_bearing_deg > 0 && max_bearing_deg <= 180)) return invalid("max_bearing_deg", "must be in (0, 180]");
  if (!(min_distance_m >= 0)) return invalid("min_distance_m", "must be >= 0");
  if (max_goals < 1) return invalid("max_goals", "must be >= 1");
  if (!(tick_s > 0)) return invalid("tick_s", "must be > 0");
  if (!(max_time_s > 0)) return invalid("max_time_s", "must be > 0");
  if (!(navigation_timeout_s > 0)) return invalid("navigation_timeout_s", "must be > 0");
  return std::nullopt;
}

Eigen::Vector2d location_centre(const base::Scene& scene, const std::string& location) {
  if (!scene.world) throw InvalidArgument("location", "the scene has no world to find '" + location + "' in");
  const world::Location* l = scene.world->semantics.find_location(location);
  if (l == nullptr) throw InvalidArgument("location", "no location '" + location + "' in the world");
  const world::BoundingBox box = world::bounding_box(l->area);
  if (box.empty()) throw InvalidArgument("location", "location '" + location + "' has no area");
  return 0.5 * (box.min + box.max);
}

std::vector<topology::Viewpoint> facing_viewpoints(const base::Scene& scene, const Eigen::Vector2d& centre,
                                                   const NearestOptions& options) {
  throw_if_invalid(options.validate(), "NearestOptions");
  const double max_bearing = radians(options.max_bearing_deg);
  std::vector<std::pair<double, topology::Viewpoint>> found;
  for (const auto& v : scene.topomap.viewpoints()) {
    const Eigen::Vector2d d = centre - Eigen::Vector2d(v.x, v.y);
    const double distance = d.norm();
    if (distance < options.min_distance_m || distance == 0) continue;
    if (std::abs(wrap_pi(std::atan2(d.y(), d.x()) - v.theta)) <= max_bearing) found.emplace_back(distance, v);
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<topology::Viewpoint> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

execution::ExecutorResult drive_to_first_reached(std::span<const topology::Viewpoint> candidates,
                                                 execution::Robot robot, const NearestOptions& options,
                                                 const std::atomic<bool>* cancel) {
  throw_if_invalid(options.validate(), "NearestOptions");
  const Stopwatch wall;
  execution::ExecutorResult r;
  const double t0 = robot.clock.now();
  execution::Pose2D last = robot.navigator.pose();
  auto finish = [&](execution::ExecutorStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    r.sim_time_s = robot.clock.now() - t0;
    r.timing.wall_s = wall.seconds();
    return r;
  };
  if (candidates.empty()) return finish(execution::ExecutorStatus::NothingVisible, "no viewpoint to drive to");
  int goals = 0;
  for (const auto& v : candidates) {
    if (goals == options.max_goals) break;
    if (std::find(r.unreachable_places.begin(), r.unreachable_places.end(), v.place_id) != r.unreachable_places.end())
      continue;
    const std::uint64_t id = robot.navigator.send_goal({v.x, v.y, v.theta});
    if (goals++ > 0) ++r.goal_changes;
    double moved_at = robot.clock.now();
    execution::Pose2D anchor = robot.navigator.pose();  // where the robot last moved 0.05 m (or turned 0.05 rad) from
    for (;;) {
      if (cancel != nullptr && cancel->load()) {
        robot.navigator.cancel();
        return finish(execution::ExecutorStatus::Cancelled, "cancelled");
      }
      const double now = robot.clock.now();
      if (now - t0 >= options.max_time_s) {
        robot.navigator.cancel();
        return finish(execution::ExecutorStatus::TimeBudget, "the time budget ran out");
      }
      const auto state = robot.navigator.state();
      if (state.goal_id == id && state.status == execution::NavigationStatus::Reached) {
        r.image = robot.camera.capture();
        r.final_viewpoint = visibility::ViewpointScore{v.id, v.place_id, v.x, v.y, v.theta};
        return finish(execution::ExecutorStatus::Answered, "reached viewpoint " + std::to_string(v.id));
      }
      if (state.goal_id == id && state.status != execution::NavigationStatus::Active) break;  // failed
      if (now - moved_at >= options.navigation_timeout_s) {
        robot.navigator.cancel();
        break;
      }
      robot.clock.sleep_until(now + options.tick_s);
      const execution::Pose2D p = robot.navigator.pose();
      const double step = std::hypot(p.x - last.x, p.y - last.y);
      if (step > 0 || p.theta != last.theta) {
        r.distance_m += step;
        r.path.push_back(p);
        last = p;
      }
      if (std::hypot(p.x - anchor.x, p.y - anchor.y) >= 0.05 || std::abs(wrap_pi(p.theta - anchor.theta)) >= 0.05) {
        anchor = p;
        moved_at = robot.clock.now();
      }
    }
    r.unreachable_places.push_back(v.place_id);
  }
  return finish(execution::ExecutorStatus::Unreachable, "none of the viewpoints tried was reached");
}

execution::ExecutorResult drive_to_nearest(const base::Scene& scene, const std::string& location,
                                           execution::Robot robot, const NearestOptions& options,
                                           const std::atomic<bool>* cancel) {
  const auto candidates = facing_viewpoints(scene, location_centre(scene, location), options);
  return drive_to_first_reached(candidates, robot, options, cancel);
}

}  // namespace qaview::experiment

#include "qaview/memory/patrol.hpp"

#include "qaview/execution/frame_insert.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace qaview::memory {

using execution::NavigationStatus;
using execution::Pose2D;

Validation PatrolOptions::validate() const {
  if (!(tick_s > 0)) return invalid("tick_s", "must be > 0 seconds");
  if (!(goal_timeout_s > 0)) return invalid("goal_timeout_s", "must be > 0 seconds");
  if (!(max_time_s > 0)) return invalid("max_time_s", "must be > 0 seconds");
  if (!std::isfinite(floor_z_m)) return invalid("floor_z_m", "must be finite");
  if (!(ground_clearance_m >= 0)) return invalid("ground_clearance_m", "must be >= 0 metres");
  return std::nullopt;
}

namespace {

std::vector<Pose2D> facing_next(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Pose2D> goals;
  double heading = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i + 1 < points.size()) {
      const Eigen::Vector2d d = points[i + 1] - points[i];
      if (d.norm() > 1e-9) heading = std::atan2(d.y(), d.x());
    } else if (i > 0) {
      const Eigen::Vector2d d = points[i] - points[i - 1];
      if (d.norm() > 1e-9) heading = std::atan2(d.y(), d.x());
    }
    goals.push_back({points[i].x(), points[i].y(), heading});
  }
  return goals;
}

}  // namespace

PatrolResult patrol(execution::Robot robot, const std::vector<Pose2D>& goals, Recorder& recorder,
                    world::VoxelMap* voxels, const PatrolOptions& o, const std::atomic<bool>* cancel) {
  throw_if_invalid(o.validate(), "PatrolOptions");
  PatrolResult r;
  const double start = robot.clock.now();
  double next_tick = start;
  Pose2D pose = robot.navigator.pose();
  r.path.push_back(pose);
  recorder.observe(pose, start);
  const auto tick = [&] {
    next_tick += o.tick_s;
    robot.clock.sleep_until(next_tick);
    const Pose2D now = robot.navigator.pose();
    const double moved = std::hypot(now.x - pose.x, now.y - pose.y);
    r.distance_m += moved;
    if (moved > 0.01 || std::abs(now.theta - pose.theta) > 0.01) r.path.push_back(now);
    pose = now;
    while (auto frame = robot.depth.poll()) {
      if (!voxels) continue;
      execution::insert_frame(*voxels, *frame, {o.floor_z_m, o.ground_clearance_m});
      ++r.frames;
    }
    recorder.observe(pose, robot.clock.now());
  };
  for (const Pose2D& goal : goals) {
    PatrolLeg leg;
    leg.goal = goal;
    const std::uint64_t id = robot.navigator.send_goal(goal);
    const double leg_start = robot.clock.now();
    while (true) {
      if (cancel && cancel->load()) {
        robot.navigator.cancel();
        r.cancelled = true;
        break;
      }
      if (robot.clock.now() - start > o.max_time_s) {
        robot.navigator.cancel();
        r.out_of_time = true;
        break;
      }
      tick();
      const auto state = robot.navigator.state();
      if (state.goal_id != id) continue;
      if (state.status == NavigationStatus::Reached || state.status == NavigationStatus::Failed ||
          state.status == NavigationStatus::Cancelled) {
        leg.status = state.status;
        leg.reason = state.reason;
        break;
      }
      if (robot.clock.now() - leg_start > o.goal_timeout_s) {
        robot.navigator.cancel();
        leg.status = NavigationStatus::Failed;
        leg.reason = "timeout";
        break;
      }
    }
    leg.end_time = robot.clock.now() - start;
    if (r.cancelled || r.out_of_time) leg.status = NavigationStatus::Cancelled;
    r.legs.push_back(leg);
    if (r.cancelled || r.out_of_time) break;
  }
  r.time_s = robot.clock.now() - start;
  return r;
}

std::vector<Pose2D> route_goals(const std::vector<Eigen::Vector2d>& points) {
  if (points.empty()) throw InvalidArgument("route", "needs at least one point");
  return facing_next(points);
}

std::vector<Pose2D> random_place_goals(const topology::TopologicalMap& map, int count, std::uint64_t seed) {
  if (map.places.empty()) throw InvalidArgument("map", "has no place");
  if (count < 1) throw InvalidArgument("count", "must be >= 1");
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> order;
  std::vector<Eigen::Vector2d> points;
  while (static_cast<int>(points.size()) < count) {
    if (order.empty()) {
      for (std::size_t i = 0; i < map.places.size(); ++i) order.push_back(i);
      std::shuffle(order.begin(), order.end(), rng);
    }
    points.push_back(map.places[order.back()].position);
    order.pop_back();
  }
  return facing_next(points);
}

std::vector<Pose2D> tour_goals(const topology::TopologicalMap& map, const Pose2D& start) {
  if (map.places.empty()) throw InvalidArgument("map", "has no place");
  std::vector<char> done(map.places.size(), 0);
  std::vector<Eigen::Vector2d> points;
  Eigen::Vector2d at(start.x, start.y);
  for (std::size_t k = 0; k < map.places.size(); ++k) {
    std::size_t best = 0;
    double best_d = 1e300;
    for (std::size_t i = 0; i < map.places.size(); ++i) {
      const double d = (map.places[i].position - at).norm();
      if (!done[i] && d < best_d) {
        best_d = d;
        best = i;
      }
    }
    done[best] = 1;
    at = map.places[best].position;
    points.push_back(at);
  }
  return facing_next(points);
}

}  // namespace qaview::memory

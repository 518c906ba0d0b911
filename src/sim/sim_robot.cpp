#include "qaview/sim/sim_robot.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "qaview/core/error.hpp"
#include "sim/detail/clearance.hpp"

namespace qaview::sim {
namespace {

using detail::format_m;
using detail::format_xy;

constexpr int kKeyOffset = 32768;
/// Refused steps for one goal before the robot gives up on it.
constexpr int kMaxBumpsPerGoal = 20;

double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

bool positive(double v) {
  return std::isfinite(v) && v > 0;
}

}  // namespace

Validation RobotOptions::validate() const {
  if (!positive(radius_m)) return invalid("radius_m", "must be finite and > 0 metres");
  if (!positive(height_m)) return invalid("height_m", "must be finite and > 0 metres");
  if (!positive(max_speed_mps)) return invalid("max_speed_mps", "must be finite and > 0");
  if (!positive(max_turn_rps)) return invalid("max_turn_rps", "must be finite and > 0");
  if (!positive(heading_tolerance_rad)) return invalid("heading_tolerance_rad", "must be finite and > 0");
  if (!(std::isfinite(min_obstacle_height_m) && min_obstacle_height_m >= 0 && min_obstacle_height_m < height_m))
    return invalid("min_obstacle_height_m", "must be in [0, height_m)");
  if (!std::isfinite(floor_z_m)) return invalid("floor_z_m", "must be finite");
  auto p = planner;
  p.robot_radius_m = radius_m;
  return nested("planner", p.validate());
}

SimRobot::SimRobot(const world::OccupancyMap& map, const world::SemanticMap& semantics, const TrueWorld& truth,
                   execution::Pose2D start, RobotOptions options)
    : truth_(&truth),
      options_((throw_if_invalid(options.validate(), "RobotOptions"), std::move(options))),
      planner_(map, semantics,
               [&] {
                 auto p = options_.planner;
                 p.robot_radius_m = options_.radius_m;
                 return p;
               }()),
      pose_(start) {
  options_.planner.robot_radius_m = options_.radius_m;
  // The true obstacle columns: occupied voxels whose box reaches into the robot's height band.
  columns_ = truth.obstacle_columns(options_.floor_z_m, options_.floor_z_m + options_.height_m);
  const Eigen::Vector2d p(start.x, start.y);
  const auto& g = planner_.geometry();
  const Eigen::Vector2i cell = g.world_to_cell(p);
  if (!std::isfinite(start.theta) || !g.contains(cell.x(), cell.y()))
    throw InvalidArgument("start", format_xy(p) + " is outside the map (or not finite)");
  if (const double c = true_clearance(p, options_.radius_m + 0.1); c < options_.radius_m)
    throw InvalidArgument("start", "the robot at " + format_xy(p) + " would overlap a true obstacle (clearance " +
                                       format_m(c) + " < radius " + format_m(options_.radius_m) + ")");
  trajectory_.push_back(pose_);
}

double SimRobot::true_clearance(const Eigen::Vector2d& p, double limit_m) const {
  const double res = truth_->resolution();
  const ObstacleColumns& c = *columns_;
  const Eigen::Vector2d origin((c.kx0 - kKeyOffset) * res, (c.ky0 - kKeyOffset) * res);
  return detail::square_clearance(p, origin, res, limit_m,
                                  [&](int cx, int cy) { return c.at(cx + c.kx0, cy + c.ky0); });
}

bool SimRobot::step_is_free(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  return detail::segment_keeps(a, b, options_.radius_m,
                               [&](const Eigen::Vector2d& p, double limit) { return true_clearance(p, limit); });
}

std::uint64_t SimRobot::send_goal(const execution::Pose2D& goal) {
  ++stats_.goals;
  goal_ = goal;
  state_ = {execution::NavigationStatus::Active, state_.goal_id + 1, ""};
  bumps_this_goal_ = 0;
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.theta)) {
    fail("the goal is not finite");
    return state_.goal_id;
  }
  plan_to_goal(false);
  return state_.goal_id;
}

void SimRobot::cancel() {
  if (state_.status != execution::NavigationStatus::Active) return;
  state_.status = execution::NavigationStatus::Cancelled;
  path_.clear();
  phase_ = Phase::Idle;
}

void SimRobot::fail(std::string reason) {
  state_.status = execution::NavigationStatus::Failed;
  state_.reason = std::move(reason);
  path_.clear();
  phase_ = Phase::Idle;
}

void SimRobot::plan_to_goal(bool replan) {
  ++stats_.plans;
  if (replan) ++stats_.replans;
  Plan plan = planner_.plan({pose_.x, pose_.y}, {goal_.x, goal_.y});
  if (!plan.ok()) {
    fail(blocked_reason(plan));
    return;
  }
  path_.assign(plan.waypoints.begin() + 1, plan.waypoints.end());
  phase_ = path_.empty() ? Phase::FinalTurn : Phase::Turning;
}

std::string SimRobot::label_near(const Eigen::Vector2d& p, double reach_m, bool off_map) const {
  // The labelled instance most present in the robot's height band among the true columns within
  // reach_m of p (with off_map, only columns M2D does not have: what the map does not know).
  const double res = truth_->resolution();
  const TruthLabels& labels = truth_->labels();
  const auto z_lo = static_cast<std::uint32_t>(std::floor(options_.floor_z_m / res) + kKeyOffset);
  const auto z_hi = static_cast<std::uint32_t>(std::floor((options_.floor_z_m + options_.height_m) / res) + kKeyOffset);
  const int r = static_cast<int>(std::ceil(reach_m / res));
  const int cx = static_cast<int>(std::floor(p.x() / res)) + kKeyOffset;
  const int cy = static_cast<int>(std::floor(p.y() / res)) + kKeyOffset;
  std::map<InstanceId, std::size_t> votes;
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x) {
      if (x < 0 || y < 0 || x > 65535 || y > 65535) continue;
      if (off_map && planner_.map_obstacle_at({(x - kKeyOffset + 0.5) * res, (y - kKeyOffset + 0.5) * res})) continue;
      for (const LabelRun& run : labels.column(static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y))) {
        const std::uint32_t a = std::max(run.z0, z_lo), b = std::min(run.z1, z_hi);
        if (a < b && labels.class_name_of(run.instance) != "floor") votes[run.instance] += b - a;
      }
    }
  if (votes.empty()) return "an obstacle";
  const auto best =
      std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  return labels.class_name_of(best->first) + " '" + labels.instances()[best->first].name + "'";
}

std::string SimRobot::blocked_reason(const Plan& failed) {
  const std::string base = "no path to " + format_xy({goal_.x, goal_.y}) + ": ";
  if (failed.status == PlanStatus::GoalOutside || failed.status == PlanStatus::GoalInaccessible ||
      failed.status == PlanStatus::StartOutside)
    return base + failed.reason;
  // Does what the robot has seen block a way the map has? Then name what blocks it.
  Plan on_map = planner_.plan({pose_.x, pose_.y}, {goal_.x, goal_.y}, /*map_only=*/true);
  if (!on_map.ok()) return base + failed.reason;
  const auto& g = planner_.geometry();
  const auto& seen = planner_.seen_obstacles();
  const Eigen::Vector2d start(pose_.x, pose_.y);
  const double lethal = options_.radius_m + planner_.options().clearance_margin_m;
  for (std::size_t i = 1; i < on_map.waypoints.size(); ++i) {
    const Eigen::Vector2d a = on_map.waypoints[i - 1], b = on_map.waypoints[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * g.resolution))));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / n);
      const Eigen::Vector2i c = g.world_to_cell(q);
      if ((q - start).norm() < planner_.options().start_escape_m || planner_.traversable(c.x(), c.y())) continue;
      // The seen obstacle cell nearest to q blocks it: name what the truth has there.
      const int r = static_cast<int>(std::ceil(lethal / g.resolution)) + 1;
      double best = 1e9;
      Eigen::Vector2d at = q;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int x = c.x() + dx, y = c.y() + dy;
          if (!g.contains(x, y) || !seen[g.index(x, y)]) continue;
          const Eigen::Vector2d o = g.cell_center(x, y);
          if ((o - q).norm() < best) best = (o - q).norm(), at = o;
        }
      if (best > lethal + g.resolution) continue;
      return base + "the way at " + format_xy(at) + " is blocked by " + label_near(at, lethal + g.resolution, true) +
             ", seen by the robot where the map has a way";
    }
  }
  return base + failed.reason;
}

void SimRobot::step(double dt) {
  if (!(dt > 0) || state_.status != execution::NavigationStatus::Active) return;
  const execution::Pose2D before = pose_;
  double t = dt;
  const double w = options_.max_turn_rps, v = options_.max_speed_mps;
  auto turn_toward = [&](double heading) {
    const double err = wrap(heading - pose_.theta);
    if (std::abs(err) <= options_.heading_tolerance_rad) {
      stats_.turned_rad += std::abs(err);
      pose_.theta = wrap(heading);
      return true;
    }
    const double turn = std::min(std::abs(err), w * t);
    pose_.theta = wrap(pose_.theta + std::copysign(turn, err));
    stats_.turned_rad += turn;
    t -= turn / w;
    return false;
  };
  while (t > 1e-12 && state_.status == execution::NavigationStatus::Active) {
    const Eigen::Vector2d p(pose_.x, pose_.y);
    if (phase_ == Phase::FinalTurn) {
      if (turn_toward(goal_.theta)) {
        state_.status = execution::NavigationStatus::Reached;
        phase_ = Phase::Idle;
      }
      continue;
    }
    if (path_.empty()) {
      phase_ = Phase::FinalTurn;
      continue;
    }
    const Eigen::Vector2d target = path_.front();
    const double d = (target - p).norm();
    if (d < 1e-9) {
      path_.erase(path_.begin());
      phase_ = path_.empty() ? Phase::FinalTurn : Phase::Turning;
      continue;
    }
    if (phase_ == Phase::Turning) {
      if (turn_toward(std::atan2(target.y() - p.y(), target.x() - p.x()))) phase_ = Phase::Driving;
      continue;
    }
    // Driving straight to the waypoint, every step checked against the truth.
    const double move = std::min(d, v * t);
    const Eigen::Vector2d next = move >= d ? target : Eigen::Vector2d(p + (target - p) * (move / d));
    if (!step_is_free(p, next)) {
      ++stats_.bumps;
      // Learn the true obstacle cells within reach of the refused position, then re-plan.
      const double res = truth_->resolution();
      std::vector<Eigen::Vector2d> touched;
      const double reach = options_.radius_m + planner_.options().clearance_margin_m;
      for (double y = next.y() - reach; y <= next.y() + reach; y += 0.5 * res)
        for (double x = next.x() - reach; x <= next.x() + reach; x += 0.5 * res) {
          const int kx = static_cast<int>(std::floor(x / res)) + kKeyOffset;
          const int ky = static_cast<int>(std::floor(y / res)) + kKeyOffset;
          if (columns_->at(kx, ky)) touched.emplace_back(x, y);
        }
      planner_.add_obstacles(touched);
      if (++bumps_this_goal_ > kMaxBumpsPerGoal) {
        fail("blocked at " + format_xy(next) + " by " + label_near(next, reach, false) +
             ", which the robot met without seeing it");
        break;
      }
      plan_to_goal(true);
      break;
    }
    pose_.x = next.x();
    pose_.y = next.y();
    stats_.distance_m += move;
    t -= move / v;
    if (move >= d) {
      path_.erase(path_.begin());
      phase_ = path_.empty() ? Phase::FinalTurn : Phase::Turning;
    }
  }
  if (!(pose_ == before)) trajectory_.push_back(pose_);
}

void SimRobot::observe(const execution::DepthFrame& frame) {
  ++stats_.frames_seen;
  const double lo = options_.floor_z_m + options_.min_obstacle_height_m, hi = options_.floor_z_m + options_.height_m;
  std::vector<Eigen::Vector2d> obstacles;
  for (const auto& q : frame.points)
    if (q.allFinite() && q.z() >= lo && q.z() <= hi) obstacles.emplace_back(q.x(), q.y());
  if (planner_.add_obstacles(obstacles) == 0) return;
  if (state_.status != execution::NavigationStatus::Active || path_.empty()) return;
  if (!planner_.path_clear(remaining_path())) plan_to_goal(true);
}

std::vector<Eigen::Vector2d> SimRobot::remaining_path() const {
  std::vector<Eigen::Vector2d> out;
  if (state_.status != execution::NavigationStatus::Active) return out;
  out.emplace_back(pose_.x, pose_.y);
  out.insert(out.end(), path_.begin(), path_.end());
  return out;
}

}  // namespace qaview::sim

#pragma once
// A minimal robot double for the executor's loop logic: it moves in straight lines toward its
// goal (it does NOT plan around walls — the loop's tests do not depend on that; qaview::sim is the
// robot that obeys the true world), turns to the goal's yaw, and sees the true world through a
// small depth camera ray-cast with Embree. Failures and silences are scripted per test.

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <vector>

#include "qaview/execution/robot.hpp"
#include "qaview/visibility/camera_rays.hpp"
#include "qaview/visibility/ray_caster.hpp"
#include "qaview/world/voxel_map.hpp"

namespace qaview::test {

struct FakeRobot {
  // Scripted behaviour.
  std::function<bool(const execution::Pose2D& goal)> fails;  ///< goals the navigator fails on ("no path")
  bool never_reports = false;                                ///< the navigator stays active and the robot does not move
  bool nan_points = false;  ///< every frame also holds a NaN point and one far outside the octree
  double speed = 0.5, turn_rate = 1.0, frame_period = 0.5;

  // State.
  double time = 0;
  execution::Pose2D pose;
  std::optional<execution::Pose2D> goal;
  execution::NavigationState state;
  double next_frame = 0;
  std::vector<execution::DepthFrame> frames;  ///< every frame produced, in order
  std::size_t polled = 0;
  int cancels = 0;

  const world::VoxelMap* truth = nullptr;
  std::unique_ptr<visibility::RayCaster> caster;

  FakeRobot(const world::VoxelMap& true_world, execution::Pose2D start) : pose(start), truth(&true_world) {
    caster = std::make_unique<visibility::EmbreeRayCaster>(true_world.octree());
  }

  void step(double dt) {
    time += dt;
    if (goal && state.status == execution::NavigationStatus::Active && !never_reports) {
      const double dx = goal->x - pose.x, dy = goal->y - pose.y, d = std::hypot(dx, dy);
      if (d > 1e-3) {
        const double s = std::min(d, speed * dt);
        pose.x += s * dx / d;
        pose.y += s * dy / d;
        pose.theta = std::atan2(dy, dx);
      } else {
        double e = std::remainder(goal->theta - pose.theta, 2 * std::numbers::pi);
        const double t = std::min(std::abs(e), turn_rate * dt);
        pose.theta += std::copysign(t, e);
        if (std::abs(e) - t < 1e-6) state.status = execution::NavigationStatus::Reached;
      }
    }
    if (time + 1e-9 >= next_frame) {
      frames.push_back(capture_depth());
      next_frame += frame_period;
    }
  }

  execution::DepthFrame capture_depth() const {
    world::CameraParameters c;
    c.height_m = 1.25;
    c.hfov_deg = 58;
    c.vfov_deg = 45;
    c.rays_h = 32;
    c.rays_v = 24;
    c.max_range_m = 4.5;
    const visibility::CameraRayGrid grid(c);
    const Eigen::Vector3d origin(pose.x, pose.y, c.height_m);
    std::vector<Eigen::Vector3f> dirs;
    grid.directions(pose.theta, dirs);
    std::vector<visibility::RayHit> hits(dirs.size());
    caster->cast_from(origin.cast<float>(), dirs, c.max_range_m, hits);
    execution::DepthFrame f;
    f.stamp = time;
    f.origin = origin;
    f.max_range_m = c.max_range_m;
    for (const auto& h : hits)
      if (h.hit) f.points.push_back(truth->center(h.key).cast<float>());
    if (nan_points) {
      f.points.push_back(Eigen::Vector3f(std::nanf(""), 0, 0));
      f.points.push_back(Eigen::Vector3f(1e7f, 0, 1));
    }
    return f;
  }

  struct Clock final : execution::Clock {
    explicit Clock(FakeRobot* owner) : r(owner) {}
    FakeRobot* r;
    double now() const override { return r->time; }
    void sleep_until(double t) override {
      while (r->time + 1e-9 < t) r->step(std::min(0.05, t - r->time));
    }
  } clock{this};
  struct Nav final : execution::Navigator {
    explicit Nav(FakeRobot* owner) : r(owner) {}
    FakeRobot* r;
    std::uint64_t send_goal(const execution::Pose2D& g) override {
      r->goal = g;
      ++r->state.goal_id;
      r->state.reason.clear();
      r->state.status = execution::NavigationStatus::Active;
      if (r->fails && r->fails(g)) {
        r->state.status = execution::NavigationStatus::Failed;
        r->state.reason = "no path to the goal";
      }
      return r->state.goal_id;
    }
    execution::NavigationState state() const override { return r->state; }
    void cancel() override {
      ++r->cancels;
      if (r->state.status == execution::NavigationStatus::Active)
        r->state.status = execution::NavigationStatus::Cancelled;
    }
    execution::Pose2D pose() const override { return r->pose; }
  } nav{this};
  struct Depth final : execution::DepthSensor {
    explicit Depth(FakeRobot* owner) : r(owner) {}
    FakeRobot* r;
    std::optional<execution::DepthFrame> poll() override {
      if (r->polled >= r->frames.size()) return std::nullopt;
      return r->frames[r->polled++];
    }
  } depth{this};
  struct Cam final : execution::Camera {
    explicit Cam(FakeRobot* owner) : r(owner) {}
    FakeRobot* r;
    execution::CameraImage capture() override {
      execution::CameraImage img;
      img.image = render::Image(64, 48, {128, 128, 128});
      img.pose = execution::camera_pose(r->pose, 1.31);
      img.stamp = r->time;
      return img;
    }
  } camera{this};

  execution::Robot robot() { return {nav, depth, camera, clock}; }
};

}  // namespace qaview::test

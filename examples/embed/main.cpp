// qaview-embed: uses an installed qaview. Without arguments it builds a small room in memory
// (M2D, one annotated location with a desk, its 3D prior), drives a robot of its own through
// qaview's robot interfaces, and lets qaview's closed loop (execution::Executor) drive that robot
// to the viewpoint that sees the room's desk; with a world.yaml it loads that world instead.
// Prints a few figures and exits 0 when they are as expected.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <numeric>
#include <optional>
#include <string>

#include <qaview/qaview.hpp>

namespace {

namespace qe = qaview::execution;

/// A robot of this program's own: it lives on the line y = 1.5 m (facing +x) of a 4 m x 3 m room,
/// starts at x = 0.5 m, drives at 0.5 m/s, and the room's east wall stands at x = 3.95 m. It
/// implements qaview's Navigator, DepthSensor and Camera; its clock is simulated, so the program
/// runs faster than real time.
class LineRobot final : public qe::Navigator, public qe::DepthSensor, public qe::Camera {
public:
  static constexpr double kY = 1.5, kWall = 3.95, kRadius = 0.3, kSpeed = 0.5, kFrameEvery = 0.5;

  std::uint64_t send_goal(const qe::Pose2D& goal) override {
    state_ = {qe::NavigationStatus::Active, state_.goal_id + 1, ""};
    goal_ = goal.x;
    if (std::abs(goal.y - kY) > 1e-9 || goal.x + kRadius > kWall || goal.x < kRadius) {
      state_.status = qe::NavigationStatus::Failed;
      state_.reason =
          std::abs(goal.y - kY) > 1e-9 ? "the robot only drives along y = 1.5 m" : "the room's walls are in the way";
    }
    return state_.goal_id;
  }
  qe::NavigationState state() const override { return state_; }
  void cancel() override {
    if (state_.status == qe::NavigationStatus::Active) state_.status = qe::NavigationStatus::Cancelled;
  }
  qe::Pose2D pose() const override { return {x_, kY, 0.0}; }

  std::optional<qe::DepthFrame> poll() override {
    if (frames_.empty()) return std::nullopt;
    auto f = std::move(frames_.front());
    frames_.pop_front();
    return f;
  }

  qe::CameraImage capture() override {
    qe::CameraImage img;
    const auto shade = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - (kWall - x_) / kWall)));
    img.image = qaview::render::Image(32, 24, {shade, shade, shade});
    img.pose = qe::camera_pose(pose(), 1.3);
    img.stamp = t_;
    return img;
  }

  /// Moves the world on by dt seconds: drive, and a depth frame of the wall every kFrameEvery.
  void advance(double dt) {
    if (state_.status == qe::NavigationStatus::Active) {
      const double step = std::min(kSpeed * dt, std::abs(goal_ - x_));
      x_ += goal_ > x_ ? step : -step;
      if (std::abs(goal_ - x_) < 1e-12) state_.status = qe::NavigationStatus::Reached;
    }
    t_ += dt;
    while (next_frame_ <= t_ + 1e-9) {
      // An 8 × 6 depth image of the wall straight ahead, back-projected by qaview's helper.
      const auto k = qe::PinholeIntrinsics::from_fov(8, 6, 58.0, 45.0);
      std::vector<float> depth(48, static_cast<float>(kWall - x_));
      frames_.push_back(qe::back_project(depth, k, qe::camera_pose(pose(), 1.25), t_, 0.5, 10.0));
      next_frame_ += kFrameEvery;
    }
  }

private:
  double x_ = 0.5, t_ = 0, goal_ = 0.5, next_frame_ = 0;
  qe::NavigationState state_;
  std::deque<qe::DepthFrame> frames_;
};

/// Its clock: sleeping advances the robot's world in 0.1 s steps.
class LineClock final : public qe::Clock {
public:
  explicit LineClock(LineRobot& robot) : robot_(robot) {}
  double now() const override { return t_; }
  void sleep_until(double t) override {
    while (t_ < t) {
      const double dt = std::min(0.1, t - t_);
      robot_.advance(dt);
      t_ += dt;
    }
  }

private:
  LineRobot& robot_;
  double t_ = 0;
};

/// Drives any robot through qaview's interfaces only, as qaview's closed loop does.
int drive(qe::Robot robot) {
  robot.navigator.send_goal({3.0, LineRobot::kY, 0.0});
  std::size_t frames = 0, points = 0;
  double farthest = 0;
  while (robot.navigator.state().status == qe::NavigationStatus::Active && robot.clock.now() < 60) {
    robot.clock.sleep_until(robot.clock.now() + 0.25);
    while (auto f = robot.depth.poll()) {
      ++frames;
      points += f->points.size();
      for (const auto& p : f->points) farthest = std::max(farthest, static_cast<double>(p.x()));
    }
  }
  const bool reached = robot.navigator.state().status == qe::NavigationStatus::Reached;
  const double t = robot.clock.now(), x = robot.navigator.pose().x;
  const auto image = robot.camera.capture();
  robot.navigator.send_goal({6.0, LineRobot::kY, 0.0});
  const auto refused = robot.navigator.state();
  std::printf(
      "line robot: %s x = %.2f m at t = %.2f s, %zu depth frames (%zu points, on the wall at x = %.2f m), "
      "image %d x %d; goal x = 6: %s (%s)\n",
      reached ? "reached" : "did not reach", x, t, frames, points, farthest, image.image.width(), image.image.height(),
      qe::to_string(refused.status).c_str(), refused.reason.c_str());
  const bool ok = reached && std::abs(x - 3.0) < 1e-9 && std::abs(t - 5.0) < 0.3 && frames >= 10 &&
                  points == frames * 48 && std::abs(farthest - LineRobot::kWall) < 1e-4 &&
                  refused.status == qe::NavigationStatus::Failed;
  return ok ? 0 : 1;
}

/// The room: a 4 m x 3 m map at 0.05 m with walls on the border, one location with a desk.
qaview::base::Scene room_scene() {
  using namespace qaview::world;
  MapGeometry g;
  g.width = 80;
  g.height = 60;
  g.resolution = 0.05;
  OccupancyMap map(g, kFreeValue);
  for (int x = 0; x < g.width; ++x) map.set_value(x, 0, kOccupiedValue), map.set_value(x, g.height - 1, kOccupiedValue);
  for (int y = 0; y < g.height; ++y) map.set_value(0, y, kOccupiedValue), map.set_value(g.width - 1, y, kOccupiedValue);
  SemanticMap semantics;
  Location room;
  room.id = "room";
  room.names = {"the room"};
  room.category = "office";
  room.area = {Polygon{{{0.05, 0.05}, {3.95, 0.05}, {3.95, 2.95}, {0.05, 2.95}}, {}}};
  semantics.locations.push_back(room);
  Structure desk;
  desk.kind = StructureKind::Furniture;
  desk.id = "desk";
  desk.object_class = "desk";
  desk.polygon = Polygon{{{3.0, 1.2}, {3.6, 1.2}, {3.6, 1.8}, {3.0, 1.8}}, {}};
  semantics.structures.push_back(desk);

  qaview::base::Scene scene;
  scene.voxels = build_prior(map, semantics);
  scene.map = map;
  scene.region = room;
  // Places on the robot's line and, off it, on y = 0.8 m (which this robot cannot reach).
  int id = 0;
  for (const double y : {LineRobot::kY, 0.8})
    for (double x = 0.5; x < 3.3; x += 0.5) {
      qaview::topology::Place p;
      p.id = static_cast<int>(scene.topomap.places.size());
      p.position = {x, y};
      for (int k = 0; k < 12; ++k) p.views.push_back({id++, p.id, x, y, k * std::acos(-1.0) / 6});
      scene.topomap.places.push_back(p);
    }
  return scene;
}

int in_memory() {
  using namespace qaview::world;
  const auto scene = room_scene();
  const auto mask = location_mask(scene.map.geometry(), *scene.region);
  const int cells = std::accumulate(mask.begin(), mask.end(), 0);
  std::printf("room: %.2f m2, %d cells; prior: %zu occupied voxels\n", area(scene.region->area), cells,
              scene.voxels.occupied_count());
  // 78 × 58 inner cells; 276 border wall cells extruded to 2.0 m (40 voxels; at least 35 asked).
  return cells == 78 * 58 && scene.voxels.occupied_count() >= 276u * 35u ? 0 : 1;
}

/// qaview's closed loop drives this program's robot to the viewpoint that best sees the room's
/// desk ("any" target of the room): viewpoints off the robot's line fail and are marked unreachable.
int closed_loop() {
  const auto scene = room_scene();
  LineRobot robot;
  LineClock clock(robot);
  qe::Executor executor(scene);
  const auto r = executor.run(qaview::base::Query::about({"room", "any"}), {robot, robot, robot, clock});
  std::printf("closed loop: %s at x = %.2f m, y = %.2f m after %.1f s, %zu depth frames, %zu places unreachable\n",
              qe::to_string(r.status).c_str(), r.final_viewpoint ? r.final_viewpoint->x : -1.0,
              r.final_viewpoint ? r.final_viewpoint->y : -1.0, r.sim_time_s, r.timing.frames,
              r.unreachable_places.size());
  return r.answered() && r.image && std::abs(r.final_viewpoint->y - LineRobot::kY) < 1e-9 ? 0 : 1;
}

int from_file(const char* path) {
  const auto world = qaview::world::load_world(path);
  std::printf("%s: %d x %d cells, %zu locations, %zu people\n", path, world.map.width(), world.map.height(),
              world.semantics.locations.size(), world.knowledge.people().size());
  return world.semantics.locations.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc > 1) return from_file(argv[1]);
    LineRobot robot;
    LineClock clock(robot);
    return in_memory() | drive({robot, robot, robot, clock}) | closed_loop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qaview-embed: %s\n", e.what());
    return 1;
  }
}

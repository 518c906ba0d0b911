// The simulated robot through the execution interfaces: it reaches goals at its speeds, cannot
// pass a closed door (found only when seen) and says why, re-plans around a person in a
// doorway, learns an obstacle its camera could not see by refusing to drive into it, never
// overlaps the truth along whole drives (checked independently at every step), and everything
// is the same for the same seed; the clock, the frame queue and the injected faults.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "qaview/core/error.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/sim/simulation.hpp"
#include "sim_scenes.hpp"

using namespace qaview;
using execution::NavigationStatus;
using execution::Pose2D;

namespace {

constexpr double kPi = std::numbers::pi;

/// A 10 × 6 m floor: a hall (y 0.1 .. 3) and a room (y 3.1 .. 5.9) behind a wall at y 3.0 .. 3.1
/// with door openings at the given x intervals (free in M2D).
test::SimScene hall_and_room(std::vector<std::pair<double, double>> doors) {
  test::SimScene s(10, 6);
  s.floor();
  s.wall(0, 0, 10, 0.1);
  s.wall(0, 5.9, 10, 6);
  s.wall(0, 0, 0.1, 6);
  s.wall(9.9, 0, 10, 6);
  double x = 0.1;
  for (const auto& [a, b] : doors) {
    s.wall(x, 3.0, a, 3.1);
    x = b;
  }
  s.wall(x, 3.0, 9.9, 3.1);
  s.semantics.locations.push_back(test::rect_location("hall", 0.1, 0.1, 9.9, 3.0, true));
  s.semantics.locations.push_back(test::rect_location("room", 0.1, 3.1, 9.9, 5.9, true));
  return s;
}

/// Runs until the goal is no longer active (or `limit` simulated seconds), checking at every
/// step, independently of the simulator, that the robot's disc overlaps no true obstacle.
NavigationStatus drive(sim::Simulation& sim, const Pose2D& goal, double limit, const test::TrueFootprint& truth,
                       double* worst_clearance = nullptr, bool send = true) {
  auto robot = sim.robot();
  if (send) robot.navigator.send_goal(goal);
  const double end = sim.now() + limit;
  double worst = 1e9;
  std::size_t checked = sim.navigator().trajectory().size() - 1;
  while (robot.navigator.state().status == NavigationStatus::Active && sim.now() < end) {
    robot.clock.sleep_until(sim.now() + 0.1);
    const auto& t = sim.navigator().trajectory();
    for (; checked < t.size(); ++checked) worst = std::min(worst, truth.clearance(t[checked].x, t[checked].y));
  }
  CHECK(worst >= sim.navigator().options().radius_m - 1e-9);
  if (worst_clearance) *worst_clearance = worst;
  return robot.navigator.state().status;
}

bool passed_through(const std::vector<Pose2D>& t, double x0, double x1) {
  return std::any_of(t.begin(), t.end(),
                     [&](const Pose2D& p) { return p.x > x0 && p.x < x1 && std::abs(p.y - 3.05) < 0.1; });
}

}  // namespace

TEST_CASE("robot: reaches a goal straight ahead at 0.5 m/s and turns to its yaw at 1 rad/s", "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  const auto truth = scene.truth();
  sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, 0.0});
  auto robot = sim.robot();
  const auto id = robot.navigator.send_goal({8.0, 1.5, kPi / 2});
  CHECK(id == 1);
  CHECK(robot.navigator.state().status == NavigationStatus::Active);
  robot.clock.sleep_until(11.9);
  CHECK(robot.navigator.state().status == NavigationStatus::Active);
  robot.clock.sleep_until(12.0 + kPi / 2 + 0.05);
  CHECK(robot.navigator.state().status == NavigationStatus::Reached);
  CHECK(robot.navigator.state().goal_id == 1);
  const Pose2D p = robot.navigator.pose();
  CHECK(p.x == Approx(8.0).margin(1e-9));
  CHECK(p.y == Approx(1.5).margin(1e-9));
  CHECK(p.theta == Approx(kPi / 2).margin(1e-9));
  CHECK(sim.navigator().stats().distance_m == Approx(6.0).margin(1e-6));
  CHECK(sim.navigator().stats().turned_rad == Approx(kPi / 2).margin(2e-3));
  CHECK(robot.clock.now() >= 12.0 + kPi / 2);
}

TEST_CASE("robot: a closed door is found only when seen, and the robot stops and names it", "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  scene.add({4.5, 3.05, 0.0}, {5.5, 3.1, 2.0}, "door_room", "door", /*in_map=*/false);
  const auto truth = scene.truth();
  const test::TrueFootprint footprint(*truth, 0.0, 1.4);
  // Facing away, the robot has not seen the door: the map has a way, so the goal is accepted.
  sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, kPi});
  auto robot = sim.robot();
  robot.navigator.send_goal({5.0, 4.5, kPi / 2});
  CHECK(robot.navigator.state().status == NavigationStatus::Active);
  CHECK(drive(sim, {5.0, 4.5, kPi / 2}, 60, footprint, nullptr, /*send=*/false) == NavigationStatus::Failed);
  const auto reason = robot.navigator.state().reason;
  CHECK_THAT(reason, Catch::Contains("blocked by door 'door_room'") && Catch::Contains("seen by the robot"));
  // It never went into the doorway.
  for (const auto& p : sim.navigator().trajectory()) CHECK(p.y <= 3.05 - 0.3 + 1e-9);
  CHECK(sim.navigator().stats().replans >= 1);
}

TEST_CASE("robot: a person standing in the doorway makes it re-plan through the other door", "[sim]") {
  auto scene = hall_and_room({{3.0, 4.0}, {7.0, 8.0}});
  scene.add({3.3, 2.85, 0.0}, {3.7, 3.25, 1.7}, "visitor_door_a", "person", /*in_map=*/false);
  const auto truth = scene.truth();
  const test::TrueFootprint footprint(*truth, 0.0, 1.4);
  sim::Simulation sim(scene.map(), scene.semantics, truth, {1.0, 1.5, kPi});
  const Pose2D goal{3.5, 4.5, 0.0};
  // Planned first through the near door A.
  auto robot = sim.robot();
  robot.navigator.send_goal(goal);
  const auto first = sim.navigator().remaining_path();
  CHECK(std::all_of(first.begin(), first.end(), [](const Eigen::Vector2d& p) { return p.x() < 6.0; }));
  CHECK(drive(sim, goal, 120, footprint, nullptr, /*send=*/false) == NavigationStatus::Reached);
  CHECK(sim.navigator().stats().replans >= 1);
  CHECK(passed_through(sim.navigator().trajectory(), 7.0, 8.0));
  CHECK_FALSE(passed_through(sim.navigator().trajectory(), 3.0, 4.0));
  CHECK(sim.navigator().pose() == goal);
}

TEST_CASE("robot: an obstacle below the depth camera's view is met, learned and driven around", "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  scene.add({3.0, 1.2, 0.0}, {3.6, 1.8, 0.3}, "box_1", "package", /*in_map=*/false);  // low, 0.9 m ahead
  const auto truth = scene.truth();
  const test::TrueFootprint footprint(*truth, 0.0, 1.4);
  sim::Simulation sim(scene.map(), scene.semantics, truth, {1.8, 1.5, 0.0});
  double worst = 0;
  CHECK(drive(sim, {6.0, 1.5, 0.0}, 120, footprint, &worst) == NavigationStatus::Reached);
  CHECK(sim.navigator().stats().bumps >= 1);
  CHECK(worst >= 0.3);
  CHECK(worst < 0.4);  // it did come close: the refusal stopped it just short
}

TEST_CASE("robot: unreachable goals fail at once with the reason", "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  scene.semantics.locations[1].accessible = false;  // the room
  const auto truth = scene.truth();
  sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, 0.0});
  auto robot = sim.robot();
  robot.navigator.send_goal({5.0, 4.5, 0.0});
  CHECK(robot.navigator.state().status == NavigationStatus::Failed);
  CHECK_THAT(robot.navigator.state().reason, Catch::Contains("'room', which is not accessible"));
  robot.navigator.send_goal({50.0, 1.0, 0.0});
  CHECK(robot.navigator.state().goal_id == 2);
  CHECK_THAT(robot.navigator.state().reason, Catch::Contains("outside the map"));
  // Cancel: an active goal becomes Cancelled and the robot stops.
  robot.navigator.send_goal({8.0, 1.5, 0.0});
  robot.clock.sleep_until(2.0);
  robot.navigator.cancel();
  CHECK(robot.navigator.state().status == NavigationStatus::Cancelled);
  const auto stopped = robot.navigator.pose();
  robot.clock.sleep_until(4.0);
  CHECK(robot.navigator.pose() == stopped);
}

TEST_CASE("simulation: depth frames at the rate in simulated time, oldest first, bounded", "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  const auto truth = scene.truth();
  sim::SimulationOptions o;
  o.depth_rate_hz = 2.0;
  o.max_queued_frames = 8;
  sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, 0.0}, o);
  auto robot = sim.robot();
  CHECK(robot.clock.now() == 0.0);
  auto f = robot.depth.poll();  // the frame at t = 0
  REQUIRE(f);
  CHECK(f->stamp == 0.0);
  CHECK(f->origin.isApprox(Eigen::Vector3d(2.0, 1.5, 1.25)));
  CHECK(f->points.size() > 1000u);
  CHECK_FALSE(robot.depth.poll());
  robot.clock.sleep_until(2.0);
  CHECK(robot.clock.now() >= 2.0);
  double last = 0;
  for (int i = 1; i <= 4; ++i) {
    f = robot.depth.poll();
    REQUIRE(f);
    CHECK(f->stamp == Approx(0.5 * i));
    CHECK(f->stamp > last);
    last = f->stamp;
  }
  CHECK_FALSE(robot.depth.poll());
  robot.clock.sleep_until(10.0);  // 16 frames, 8 kept
  CHECK(sim.frames_rendered() == 21);
  CHECK(sim.frames_dropped() == 8);
  CHECK(robot.depth.poll()->stamp == Approx(6.5));
  robot.clock.sleep_until(1.0);  // the past: nothing happens
  CHECK(robot.clock.now() == Approx(10.0));
  CHECK_THROWS_AS(robot.clock.sleep_until(std::nan("")), InvalidArgument);
  // The camera: the picture at the robot's pose, with its labels kept.
  const auto img = robot.camera.capture();
  CHECK(img.image.width() == 640);
  CHECK(img.stamp == Approx(10.0));
  REQUIRE(sim.last_capture());
  CHECK(sim.last_capture()->labels.instance.size() == 640u * 480u);
}

TEST_CASE("simulation: in real time, sleeping first charges the caller's wall time, frames due meanwhile queue",
          "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  const auto truth = scene.truth();
  sim::SimulationOptions o;
  o.depth_rate_hz = 25.0;  // a frame every 2 motion steps
  o.depth.width = 16;
  o.depth.height = 12;
  auto busy = [](double s) {  // the robot's computation, in wall time
    const Stopwatch w;
    while (w.seconds() < s) {
    }
  };
  {  // Not in real time: only the time asked for passes, however long the caller computes.
    sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, 0.0}, o);
    sim.clock().sleep_until(0.1);
    busy(0.15);
    sim.clock().sleep_until(0.2);
    CHECK(sim.now() == Approx(0.2));
  }
  o.real_time = true;
  sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, 0.0}, o);
  auto robot = sim.robot();
  robot.clock.sleep_until(0.1);  // the first sleep charges nothing
  CHECK(sim.now() == Approx(0.1));
  while (robot.depth.poll()) {
  }
  busy(0.15);
  robot.clock.sleep_until(0.12);
  CHECK(sim.now() >= 0.25 - 1e-9);  // 0.1 + the 0.15 s spent, not 0.12
  // The frames due meanwhile were rendered at their due times (25 Hz), oldest first.
  std::vector<double> stamps;
  while (auto f = robot.depth.poll()) stamps.push_back(f->stamp);
  REQUIRE(stamps.size() >= 3);
  CHECK(stamps.front() == Approx(0.12));
  for (std::size_t i = 1; i < stamps.size(); ++i) CHECK(stamps[i] == Approx(stamps[i - 1] + 0.04));
  CHECK(stamps.back() <= sim.now() + 1e-9);
  // A time in the past still returns at once, the caller's time charged.
  const double before = sim.now();
  busy(0.05);
  robot.clock.sleep_until(0.0);
  CHECK(sim.now() >= before + 0.05 - 1e-9);
}

TEST_CASE("simulation: the same seed gives the same run", "[sim]") {
  auto scene = hall_and_room({{3.0, 4.0}, {7.0, 8.0}});
  scene.add({3.3, 2.85, 0.0}, {3.7, 3.25, 1.7}, "visitor_door_a", "person", false);
  const auto truth = scene.truth();
  auto run = [&](std::uint64_t seed) {
    sim::SimulationOptions o;
    o.seed = seed;
    sim::Simulation sim(scene.map(), scene.semantics, truth, {1.0, 1.5, kPi}, o);
    auto robot = sim.robot();
    robot.navigator.send_goal({3.5, 4.5, 0.0});
    std::vector<Eigen::Vector3f> points;
    while (robot.navigator.state().status == NavigationStatus::Active && robot.clock.now() < 120) {
      robot.clock.sleep_until(robot.clock.now() + 0.5);
      while (auto f = robot.depth.poll()) points.insert(points.end(), f->points.begin(), f->points.end());
    }
    return std::tuple(sim.navigator().trajectory(), points, robot.camera.capture().image.pixels());
  };
  const auto a = run(5), b = run(5), c = run(6);
  CHECK(std::get<0>(a) == std::get<0>(b));
  CHECK(std::get<1>(a) == std::get<1>(b));
  CHECK(std::get<2>(a) == std::get<2>(b));
  CHECK(std::get<1>(a) != std::get<1>(c));  // other noise
}

TEST_CASE("simulation: bad starts and truths are refused, and injected faults", "[sim]") {
  auto scene = hall_and_room({{4.5, 5.5}});
  const auto truth = scene.truth();
  try {
    sim::Simulation(scene.map(), scene.semantics, truth, {2.0, 0.2, 0.0});
    FAIL("no error");
  } catch (const InvalidArgument& e) {
    CHECK(e.parameter() == "start");
    CHECK_THAT(e.what(), Catch::Contains("true obstacle"));
  }
  CHECK_THROWS_AS(sim::Simulation(scene.map(), scene.semantics, truth, {-3.0, 1.0, 0.0}), InvalidArgument);
  test::SimScene far(2, 2);
  far.add({50, 50, 0}, {51, 51, 1}, "x", "wall");
  try {
    sim::Simulation(scene.map(), scene.semantics, far.truth(), {2.0, 1.5, 0.0});
    FAIL("no error");
  } catch (const InvalidArgument& e) {
    CHECK(e.parameter() == "truth");
  }
  sim::SimulationOptions bad;
  bad.robot.max_speed_mps = 0;
  CHECK(bad.validate()->field == "robot.max_speed_mps");
  bad = {};
  bad.robot.planner.goal_tolerance_m = -1;
  CHECK(bad.validate()->field == "robot.planner.goal_tolerance_m");

  sim::SimulationOptions faults;
  faults.faults = {true, true, true, true};
  sim::Simulation sim(scene.map(), scene.semantics, truth, {2.0, 1.5, 0.0}, faults);
  auto robot = sim.robot();
  robot.navigator.send_goal({8.0, 1.5, 0.0});
  robot.clock.sleep_until(30.0);
  CHECK(robot.navigator.state().status == NavigationStatus::Active);
  CHECK(robot.navigator.pose() == Pose2D{2.0, 1.5, 0.0});
  const auto f = robot.depth.poll();
  REQUIRE(f);
  CHECK(std::any_of(f->points.begin(), f->points.end(), [](const auto& p) { return !p.allFinite(); }));
  CHECK(std::any_of(f->points.begin(), f->points.end(), [](const auto& p) { return std::abs(p.x()) > 1e6f; }));
  CHECK_THROWS_AS(robot.camera.capture(), Error);
  robot.navigator.cancel();
  CHECK(robot.navigator.state().status == NavigationStatus::Cancelled);
}

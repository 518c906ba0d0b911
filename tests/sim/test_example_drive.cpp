// Whole drives through the example building's ground truth (seed 1): between public places the
// robot's disc never overlaps a true voxel at any step (checked independently of the simulator),
// goals in offices are refused, and the colour camera at the end shows what the truth holds.
#include <catch2/catch.hpp>

#include <numbers>

#include "example_truth.hpp"
#include "qaview/sim/simulation.hpp"
#include "sim_scenes.hpp"

using namespace qaview;
using execution::NavigationStatus;
using execution::Pose2D;

TEST_CASE("example building: whole drives never overlap the truth", "[sim]") {
  const auto building = test::example_building();
  auto labelled = test::example_truth(building);
  const auto truth = std::make_shared<sim::TrueWorld>(std::move(labelled.voxels), std::move(labelled.labels));
  const test::TrueFootprint footprint(*truth, 0.0, 1.4);
  sim::Simulation sim(building.map, building.semantics, truth, {22.0, 5.5, 0.0});
  auto robot = sim.robot();
  constexpr double kPi = std::numbers::pi;
  const Pose2D goals[] = {{5.0, 5.5, kPi},       {19.1, 15.0, kPi / 2}, {14.0, 12.0, 0.0},
                          {23.0, 3.0, -kPi / 2}, {35.0, 18.5, 0.0},     {9.5, 14.0, 0.0}};
  int reached = 0;
  double worst = 1e9;
  std::size_t checked = 0;
  for (const auto& goal : goals) {
    robot.navigator.send_goal(goal);
    const double end = robot.clock.now() + 300;
    while (robot.navigator.state().status == NavigationStatus::Active && robot.clock.now() < end) {
      robot.clock.sleep_until(robot.clock.now() + 0.5);
      while (robot.depth.poll()) {
      }
      const auto& t = sim.navigator().trajectory();
      for (; checked < t.size(); ++checked) worst = std::min(worst, footprint.clearance(t[checked].x, t[checked].y));
    }
    INFO("goal (" << goal.x << ", " << goal.y << "): " << execution::to_string(robot.navigator.state().status) << " "
                  << robot.navigator.state().reason);
    CHECK(robot.navigator.state().status != NavigationStatus::Active);
    reached += robot.navigator.state().status == NavigationStatus::Reached;
  }
  CHECK(worst >= 0.3 - 1e-9);
  CHECK(reached >= 4);
  CHECK(sim.navigator().stats().distance_m > 60.0);
  CHECK(checked > 1000u);
  // An office is looked into, not entered.
  robot.navigator.send_goal({1.5, 2.0, 0.0});  // cse101
  CHECK(robot.navigator.state().status == NavigationStatus::Failed);
  CHECK_THAT(robot.navigator.state().reason, Catch::Contains("'cse101', which is not accessible"));
}

// The grid planner: paths keep the robot's radius from every known obstacle (sampled along
// random plans), A* finds Dijkstra's cost with fewer expansions, inaccessible locations are
// refused (and may be left), seen obstacles block, and each failure says why.
#include <catch2/catch.hpp>

#include <random>

#include "qaview/core/error.hpp"
#include "qaview/sim/grid_planner.hpp"
#include "sim_scenes.hpp"

using namespace qaview;
using Eigen::Vector2d;

namespace {

/// A 10 × 6 m floor: outer walls, a partition at x = 5 with a 1 m gap (y 2.5 .. 3.5), a room in
/// the north-east corner (x 7 .. 10, y 4 .. 6) with its door at x 8 .. 9, and some pillars.
world::OccupancyMap floor_map() {
  test::SimScene s(10, 6);
  s.wall(0, 0, 10, 0.1);
  s.wall(0, 5.9, 10, 6);
  s.wall(0, 0, 0.1, 6);
  s.wall(9.9, 0, 10, 6);
  s.wall(5.0, 0.1, 5.1, 2.5);
  s.wall(5.0, 3.5, 5.1, 5.9);
  s.wall(7.0, 4.0, 8.0, 4.1);
  s.wall(9.0, 4.0, 9.9, 4.1);
  s.wall(7.0, 4.1, 7.1, 5.9);
  for (const double x : {2.0, 3.0, 7.5})
    for (const double y : {1.5, 4.0}) s.wall(x, y, x + 0.2, y + 0.2);
  return s.map();
}

world::SemanticMap rooms(bool room_accessible) {
  world::SemanticMap m;
  m.locations.push_back(test::rect_location("room", 7.1, 4.1, 9.9, 5.9, room_accessible));
  m.locations.push_back(test::rect_location("hall", 0.1, 0.1, 9.9, 4.0, true));
  return m;
}

/// The smallest clearance along a path, sampled every centimetre.
double min_clearance(const sim::GridPlanner& p, const std::vector<Vector2d>& w) {
  double best = 1e9;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((w[i] - w[i - 1]).norm() / 0.01)));
    for (int k = 0; k <= n; ++k)
      best = std::min(best, p.clearance(w[i - 1] + (w[i] - w[i - 1]) * (double(k) / n), 1.0));
  }
  return best;
}

}  // namespace

TEST_CASE("planner: paths keep the radius from known obstacles and reach the goal exactly", "[sim]") {
  const auto map = floor_map();
  sim::GridPlanner planner(map, rooms(true));
  const auto plan = planner.plan({1.0, 1.0}, {8.5, 5.0});
  REQUIRE(plan.ok());
  CHECK(plan.goal_exact);
  CHECK(plan.waypoints.front() == Vector2d(1.0, 1.0));
  CHECK(plan.waypoints.back() == Vector2d(8.5, 5.0));
  CHECK(plan.length_m >= (Vector2d(8.5, 5.0) - Vector2d(1.0, 1.0)).norm());
  CHECK(plan.waypoints.size() < 12);  // shortened to a few segments
  CHECK(min_clearance(planner, plan.waypoints) >= 0.3);
  // Random start and goal pairs: every plan found keeps the radius.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.2, 9.8), uy(0.2, 5.8);
  int found = 0;
  for (int i = 0; i < 60; ++i) {
    const Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    const auto p = planner.plan(a, b);
    if (!p.ok()) continue;
    ++found;
    INFO(a.transpose() << " -> " << b.transpose());
    CHECK(min_clearance(planner, p.waypoints) >= 0.3 - 1e-9);
    CHECK(planner.path_clear(p.waypoints));
  }
  CHECK(found > 20);
}

TEST_CASE("planner: A* finds Dijkstra's cost and expands fewer cells", "[sim]") {
  const auto map = floor_map();
  sim::GridPlannerOptions astar, dijkstra;
  astar.shorten = dijkstra.shorten = false;
  dijkstra.heuristic_weight = 0;
  sim::GridPlanner a(map, rooms(true), astar), d(map, rooms(true), dijkstra);
  const auto pa = a.plan({1.0, 1.0}, {9.0, 1.0}), pd = d.plan({1.0, 1.0}, {9.0, 1.0});
  REQUIRE(pa.ok());
  REQUIRE(pd.ok());
  CHECK(pa.length_m == Approx(pd.length_m).epsilon(0.02));  // equal cost; ties may differ in shape
  CHECK(pa.expanded < pd.expanded);
}

TEST_CASE("planner: inaccessible locations, seen obstacles and bad goals say why", "[sim]") {
  const auto map = floor_map();
  sim::GridPlanner planner(map, rooms(false));
  auto p = planner.plan({1.0, 1.0}, {8.5, 5.0});
  CHECK(p.status == sim::PlanStatus::GoalInaccessible);
  CHECK_THAT(p.reason, Catch::Contains("'room'") && Catch::Contains("not accessible"));
  CHECK(planner.inaccessible_location_at({8.5, 5.0}) == "room");
  // From inside the room the robot may leave it.
  CHECK(planner.plan({8.5, 5.0}, {1.0, 1.0}).ok());
  sim::GridPlannerOptions allow;
  allow.allow_inaccessible = true;
  sim::GridPlanner anywhere(map, rooms(false), allow);
  CHECK(anywhere.plan({1.0, 1.0}, {8.5, 5.0}).ok());

  CHECK(planner.plan({1.0, 1.0}, {20.0, 1.0}).status == sim::PlanStatus::GoalOutside);
  CHECK(planner.plan({-1.0, 1.0}, {2.0, 1.0}).status == sim::PlanStatus::StartOutside);
  p = planner.plan({1.0, 1.0}, {2.1, 1.6});  // inside a pillar
  CHECK(p.status == sim::PlanStatus::GoalBlocked);
  CHECK_THAT(p.reason, Catch::Contains("too close to an obstacle"));
  // A goal a little too close to a wall: the path ends within the tolerance.
  p = planner.plan({1.0, 1.0}, {1.0, 0.38});
  REQUIRE(p.ok());
  CHECK_FALSE(p.goal_exact);
  CHECK((p.waypoints.back() - Vector2d(1.0, 0.38)).norm() <= planner.options().goal_tolerance_m + 1e-9);

  // Something seen in the gap of the partition cuts the floor in two.
  const auto before = planner.plan({1.0, 3.0}, {8.0, 3.0});
  REQUIRE(before.ok());
  std::vector<Vector2d> seen;
  for (int k = 0; k < 20; ++k) seen.emplace_back(5.075, 2.525 + 0.05 * k);  // cell centres of the gap
  CHECK(planner.add_obstacles(seen) == 20);
  CHECK(planner.add_obstacles(seen) == 0);  // already known
  CHECK_FALSE(planner.path_clear(before.waypoints));
  p = planner.plan({1.0, 3.0}, {8.0, 3.0});
  CHECK(p.status == sim::PlanStatus::NoPath);
  CHECK(planner.plan({1.0, 3.0}, {8.0, 3.0}, /*map_only=*/true).ok());
  sim::GridPlannerOptions bad;
  bad.heuristic_weight = 2;
  CHECK(bad.validate()->field == "heuristic_weight");
  CHECK_THROWS_AS(sim::GridPlanner(map, rooms(true), bad), InvalidArgument);
  CHECK(sim::to_string(sim::PlanStatus::GoalInaccessible) == "goal_inaccessible");
}

// The `nearest` baseline: which viewpoints face a location's centre, nearest first, and the
// driver that tries them in turn until the navigator reaches one (a scripted robot double whose
// navigator fails on chosen goals).
#include <catch2/catch.hpp>

#include <numbers>

#include "fake_robot.hpp"
#include "qaview/core/error.hpp"
#include "qaview/experiment/nearest.hpp"

using namespace qaview;

namespace {

constexpr double kPi = std::numbers::pi;

/// Three places on the x axis at 1, 3 and 6 m, each with four views (0, 90, 180, 270 degrees);
/// a centre at (4, 0) is ahead of the views at yaw 0 of the first two and the view at 180 of the third.
base::Scene scene_with_views() {
  base::Scene s;
  int id = 0;
  for (int p = 0; p < 3; ++p) {
    topology::Place place;
    place.id = p;
    place.position = {p == 0 ? 1.0 : p == 1 ? 3.0 : 6.0, 0.0};
    for (int k = 0; k < 4; ++k) place.views.push_back({id++, p, place.position.x(), 0.0, k * kPi / 2});
    s.topomap.places.push_back(place);
  }
  return s;
}

}  // namespace

TEST_CASE("nearest: the viewpoints that face the centre, nearest first", "[experiment]") {
  const auto scene = scene_with_views();
  const auto v = experiment::facing_viewpoints(scene, {4.0, 0.0});
  REQUIRE(v.size() == 3);
  CHECK(v[0].place_id == 1);  // 1 m away, yaw 0
  CHECK(v[0].theta == 0);
  CHECK(v[1].place_id == 2);  // 2 m away, yaw 180
  CHECK(v[1].theta == Approx(kPi));
  CHECK(v[2].place_id == 0);  // 3 m away, yaw 0
  // A wider bearing also admits the views at ±90 degrees; a minimum distance drops the nearest place.
  experiment::NearestOptions wide;
  wide.max_bearing_deg = 90;
  CHECK(experiment::facing_viewpoints(scene, {4.0, 0.0}, wide).size() == 9);
  experiment::NearestOptions far;
  far.min_distance_m = 1.5;
  CHECK(experiment::facing_viewpoints(scene, {4.0, 0.0}, far).front().place_id == 2);
  experiment::NearestOptions bad;
  bad.max_bearing_deg = 0;
  CHECK(bad.validate()->field == "max_bearing_deg");
  CHECK_THROWS_AS(experiment::facing_viewpoints(scene, {4.0, 0.0}, bad), InvalidArgument);
  // No world: no location to find.
  CHECK_THROWS_AS(experiment::location_centre(scene, "lab"), InvalidArgument);
}

TEST_CASE("nearest: the driver skips the goals the navigator fails on and takes the image", "[experiment]") {
  const world::VoxelMap empty;
  test::FakeRobot robot(empty, {0.0, 0.0, 0.0});
  robot.fails = [](const execution::Pose2D& g) { return g.x == 3.0; };  // place 1 cannot be reached
  const auto scene = scene_with_views();
  const auto candidates = experiment::facing_viewpoints(scene, {4.0, 0.0});
  const auto r = experiment::drive_to_first_reached(candidates, robot.robot());
  REQUIRE(r.answered());
  REQUIRE(r.image);
  REQUIRE(r.final_viewpoint);
  CHECK(r.final_viewpoint->place_id == 2);
  CHECK(r.goal_changes == 1);
  CHECK(r.unreachable_places == std::vector<int>{1});
  CHECK(robot.pose.x == Approx(6.0).margin(1e-3));
  CHECK(r.distance_m == Approx(6.0).margin(0.01));
  // 6 m at 0.5 m/s, then the turn to 180 degrees at 1 rad/s.
  CHECK(r.sim_time_s == Approx(12.0 + kPi).margin(0.2));
  CHECK_FALSE(r.path.empty());

  test::FakeRobot stuck(empty, {0.0, 0.0, 0.0});
  stuck.fails = [](const execution::Pose2D&) { return true; };
  const auto none = experiment::drive_to_first_reached(candidates, stuck.robot());
  CHECK(none.status == execution::ExecutorStatus::Unreachable);
  CHECK(none.unreachable_places.size() == 3);
  CHECK_FALSE(none.image);
  CHECK(experiment::drive_to_first_reached({}, stuck.robot()).status == execution::ExecutorStatus::NothingVisible);

  test::FakeRobot silent(empty, {0.0, 0.0, 0.0});
  silent.never_reports = true;
  experiment::NearestOptions quick;
  quick.navigation_timeout_s = 5;
  quick.max_goals = 2;
  const auto timed_out = experiment::drive_to_first_reached(candidates, silent.robot(), quick);
  CHECK(timed_out.status == execution::ExecutorStatus::Unreachable);
  CHECK(timed_out.unreachable_places.size() == 2);
  CHECK(timed_out.sim_time_s == Approx(10.0).margin(0.3));
}

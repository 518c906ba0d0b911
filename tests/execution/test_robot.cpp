// The robot interfaces' helpers: pinhole intrinsics, back-projection of a depth image, the
// camera pose convention, the steady clock.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/execution/robot.hpp"

using namespace qaview;
using namespace qaview::execution;

TEST_CASE("from_fov puts the edge pixel centres at half the field of view") {
  const auto k = PinholeIntrinsics::from_fov(160, 120, 58.0, 45.0);
  CHECK(k.cx == Approx(79.5));
  CHECK(k.cy == Approx(59.5));
  // Pixel 0's ray makes hfov/2 with the axis.
  CHECK(std::atan2(k.cx, k.fx) * 180 / std::numbers::pi == Approx(29.0));
  CHECK(std::atan2(k.cy, k.fy) * 180 / std::numbers::pi == Approx(22.5));
  CHECK_FALSE(k.validate());
  auto bad = k;
  bad.fx = 0;
  REQUIRE(bad.validate());
  CHECK(bad.validate()->field == "fx");
  CHECK_THROWS_AS(PinholeIntrinsics::from_fov(0, 120, 58, 45), InvalidArgument);
  CHECK_THROWS_AS(PinholeIntrinsics::from_fov(160, 120, 180, 45), InvalidArgument);
  CHECK_THROWS_AS(PinholeIntrinsics::from_fov(160, 120, 58, 0), InvalidArgument);
}

TEST_CASE("camera_pose: optical z along the yaw, x to the right, y down, at the height") {
  const auto t = camera_pose({1.0, 2.0, std::numbers::pi / 2}, 1.25);
  CHECK(t.translation().isApprox(Eigen::Vector3d(1, 2, 1.25)));
  // Facing +y: optical z = +y, optical x (right) = +x, optical y (down) = -z.
  CHECK((t.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  CHECK((t.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  CHECK((t.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  // Positive pitch looks up.
  const auto up = camera_pose({0, 0, 0}, 1.0, 0.3);
  const Eigen::Vector3d axis = up.linear() * Eigen::Vector3d::UnitZ();
  CHECK(axis.z() == Approx(std::sin(0.3)));
  CHECK(axis.x() == Approx(std::cos(0.3)));
}

TEST_CASE("back_project: a flat wall 2 m ahead gives points on the plane x = 2") {
  const auto k = PinholeIntrinsics::from_fov(8, 6, 58.0, 45.0);
  std::vector<float> depth(48, 2.0f);
  depth[0] = 0.0f;           // no return
  depth[1] = std::nanf("");  // no return
  depth[2] = 0.1f;           // below the minimum range
  const auto frame = back_project(depth, k, camera_pose({0, 0, 0}, 1.25), 7.5, 0.5, 4.5);
  CHECK(frame.stamp == 7.5);
  CHECK(frame.origin.isApprox(Eigen::Vector3d(0, 0, 1.25)));
  REQUIRE(frame.points.size() == 45);
  for (const auto& p : frame.points) CHECK(p.x() == Approx(2.0f));
  // The top-left pixel with a return (u = 3, v = 0) lies up and to the left.
  CHECK(frame.points.front().y() > 0);
  CHECK(frame.points.front().z() > 1.25f);
  // Rays longer than the range are dropped.
  const auto far = back_project(depth, k, camera_pose({0, 0, 0}, 1.25), 0, 0.5, 2.0);
  CHECK(far.points.size() < 45);
  CHECK_THROWS_AS(back_project(std::vector<float>(47, 1.0f), k, Eigen::Isometry3d::Identity(), 0), InvalidArgument);
}

TEST_CASE("SteadyClock sleeps until the time asked") {
  SteadyClock clock;
  const double t0 = clock.now();
  clock.sleep_until(t0 + 0.02);
  CHECK(clock.now() >= t0 + 0.02);
  clock.sleep_until(t0 - 1.0);  // the past returns at once
}

TEST_CASE("navigation statuses have short names") {
  CHECK(to_string(NavigationStatus::Reached) == "reached");
  CHECK(to_string(NavigationStatus::Failed) == "failed");
}
